// Tests of the automata: minimisation to a canonical form, products, complements, binding to
// vertex kinds, and the state limit.
#include "lpe/automaton.h"

#include "lpe/parser.h"
#include "lpe/path_notation.h"

#include <gtest/gtest.h>

namespace lpe {
namespace {

CompiledExpression compiled(const char* source) {
    Expected<CompiledExpression> c = CompiledExpression::compile(source);
    EXPECT_TRUE(c.has_value()) << source;
    return std::move(c).value();
}

Path path(const char* text) {
    Expected<Path> p = parse_path(text);
    EXPECT_TRUE(p.has_value()) << text;
    return std::move(p).value();
}

TEST(AutomatonTest, MinimisationIsCanonical) {
    // Two DFAs for "letter 0 repeated an even number of times" over {0, 1}, one redundant.
    const Dfa small(2, 0, {1, 2, 0, 2, 2, 2}, {true, false, false});
    const Dfa big(2, 0, {1, 3, 2, 3, 1, 3, 3, 3}, {true, false, true, false});
    EXPECT_EQ(big.minimised().state_count(), 3u);
    EXPECT_EQ(small.minimised(), big.minimised());
    EXPECT_TRUE(small.accepts({0, 0}));
    EXPECT_FALSE(small.accepts({0}));
    EXPECT_FALSE(small.accepts({0, 1}));
}

TEST(AutomatonTest, ProductsAndComplement) {
    const Dfa even(2, 0, {1, 2, 0, 2, 2, 2}, {true, false, false});
    const Dfa any(2, 0, {0, 0}, {true});
    Expected<Dfa> both = product(even, any, BooleanOp::Intersection, 100);
    ASSERT_TRUE(both.has_value());
    EXPECT_EQ(both->minimised(), even.minimised());
    Expected<Dfa> rest = product(any, even, BooleanOp::Difference, 100);
    ASSERT_TRUE(rest.has_value());
    EXPECT_EQ(rest->minimised(), even.complemented().minimised());
    Expected<Dfa> none = product(even, even, BooleanOp::SymmetricDifference, 100);
    ASSERT_TRUE(none.has_value());
    EXPECT_TRUE(none->empty());
    EXPECT_FALSE(product(even, any, BooleanOp::Union, 1).has_value());
}

TEST(AutomatonTest, PresetDfasAreSmall) {
    // V-Ray's expressions need a handful of states; a regression here means lost minimisation.
    EXPECT_EQ(compiled("C<RD>L").dfa().state_count(), 5u);  // start, C, RD, L, dead
    EXPECT_EQ(compiled("C.*").dfa().state_count(), 3u);
    EXPECT_EQ(compiled("(C.*)-(C.'mcoat'.*)").dfa().state_count(),
              compiled("C[^'mcoat'].*|C").dfa().state_count());
}

TEST(AutomatonTest, MatchesPathsWithUnmentionedLabels) {
    const CompiledExpression e = compiled("C<RD'1'>L");
    EXPECT_TRUE(e.matches(path("C R:D:o=1 L")));
    EXPECT_TRUE(e.matches(path("C R:D:o=1:m=wood:lobe=coat L:o=key")));
    EXPECT_FALSE(e.matches(path("C R:D:o=2 L")));
    EXPECT_FALSE(e.matches(path("C R:D:m=1 L")));
}

TEST(AutomatonTest, BindMapsEveryKindToItsClass) {
    VertexKindTable kinds;
    for (const char* v : {"C", "R:D:o=1", "R:D:o=2", "R:G:m=1:lobe=coat", "T:S", "L:o=key", "B"}) {
        Expected<Vertex> vertex = parse_vertex(v);
        ASSERT_TRUE(vertex.has_value()) << v;
        kinds.intern(*vertex);
    }
    const KindDfa lighting_1 = compiled("C<RD'1'>L").bind(kinds);
    const KindDfa coat = compiled("C<R[GS]'mcoat'>.*").bind(kinds);
    EXPECT_EQ(lighting_1.kind_count(), kinds.size());
    auto id = [&](const char* v) { return *kinds.find(parse_vertex(v).value()); };
    EXPECT_TRUE(lighting_1.accepts({id("C"), id("R:D:o=1"), id("L:o=key")}));
    EXPECT_FALSE(lighting_1.accepts({id("C"), id("R:D:o=2"), id("L:o=key")}));
    EXPECT_TRUE(coat.accepts({id("C"), id("R:G:m=1:lobe=coat"), id("T:S"), id("B")}));
    EXPECT_FALSE(coat.accepts({id("C"), id("T:S"), id("R:G:m=1:lobe=coat"), id("B")}));
}

TEST(AutomatonTest, StateLimitIsAClearError) {
    // ".*R.{n}" needs 2^n states: the textbook blow-up (OSL issue 971).
    Expected<CompiledExpression> e = CompiledExpression::compile("C.*R.{20}L", 20000);
    ASSERT_FALSE(e.has_value());
    EXPECT_EQ(e.errors().front().kind, ErrorKind::TooManyStates);
    EXPECT_NE(e.errors().front().message.find("20000"), std::string::npos);
    // The same shape with a small n is fine.
    EXPECT_TRUE(CompiledExpression::compile("C.*R.{6}L", 20000).has_value());
    // Nested counted repeats are stopped before the automaton is built.
    Expected<CompiledExpression> nested =
        CompiledExpression::compile("C((.{256}){256}){256}L", 1000);
    ASSERT_FALSE(nested.has_value());
    EXPECT_EQ(nested.errors().front().kind, ErrorKind::TooManyStates);
}

TEST(AutomatonTest, BooleansNestInsideSequences) {
    const CompiledExpression e = compiled("C(.*&<RD>.*)(L|O)");
    EXPECT_TRUE(e.matches(path("C R:D R:G L")));
    EXPECT_FALSE(e.matches(path("C R:G R:D L")));
    EXPECT_FALSE(e.matches(path("C R:D B")));
    const CompiledExpression minus = compiled("C(.+-(<RS>+))L");
    EXPECT_TRUE(minus.matches(path("C R:D L")));
    EXPECT_TRUE(minus.matches(path("C R:S R:D L")));
    EXPECT_FALSE(minus.matches(path("C R:S R:S L")));
    const CompiledExpression complement = compiled("C^(<RS>+)L");
    EXPECT_TRUE(complement.matches(path("C L")));
    EXPECT_TRUE(complement.matches(path("C R:D L")));
    EXPECT_FALSE(complement.matches(path("C R:S L")));
}

}  // namespace
}  // namespace lpe
