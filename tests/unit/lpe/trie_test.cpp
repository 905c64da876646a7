// Tests of the signature trie and the one-pass evaluation of many expressions over it.
#include "lpe/trie.h"

#include "lpe/path_notation.h"

#include <gtest/gtest.h>

#include <random>

namespace lpe {
namespace {

TEST(TrieTest, SharesPrefixesAndKeepsParentsFirst) {
    SignatureTrie trie;
    const auto a = trie.insert({0, 1, 2});
    const auto b = trie.insert({0, 1, 3});
    const auto c = trie.insert({0, 1, 2});
    EXPECT_EQ(a, c);
    EXPECT_NE(a, b);
    EXPECT_EQ(trie.size(), 5u);  // root, 0, 0-1, 0-1-2, 0-1-3
    EXPECT_EQ(trie.parent(a), trie.parent(b));
    for (std::size_t n = 1; n < trie.size(); ++n) {
        EXPECT_LT(trie.parent(SignatureTrie::NodeId(n)), n);
    }
}

TEST(TrieTest, EvaluationEqualsRunningEachSignature) {
    VertexKindTable kinds;
    for (const char* v :
         {"C", "R:D", "R:D:o=1", "R:G:lobe=coat", "T:S", "T:D", "L:o=key", "O", "B"}) {
        kinds.intern(parse_vertex(v).value());
    }
    std::vector<CompiledExpression> expressions;
    for (const char* e : {"C.*", "C<RD>L", "C<RD>(.+L|.*[OB])", "C.'1'.*", "(C.*)-(C.'mcoat'.*)",
                          "C<T[GS]>+<RD>L", "C<TD>+L"}) {
        expressions.push_back(CompiledExpression::compile(e).value());
    }
    std::vector<KindDfa> bound;
    for (const CompiledExpression& e : expressions) {
        bound.push_back(e.bind(kinds));
    }
    std::vector<const KindDfa*> dfas;
    for (const KindDfa& d : bound) {
        dfas.push_back(&d);
    }

    // Random well-formed signatures: C, up to six scattering kinds, one emitter.
    std::mt19937 rng(7);
    SignatureTrie trie;
    std::vector<std::pair<SignatureTrie::NodeId, std::vector<VertexKindTable::KindId>>> signatures;
    for (int i = 0; i < 2000; ++i) {
        std::vector<VertexKindTable::KindId> s{0};
        const int middle = int(rng() % 7);
        for (int k = 0; k < middle; ++k) {
            s.push_back(VertexKindTable::KindId(1 + rng() % 5));
        }
        s.push_back(VertexKindTable::KindId(6 + rng() % 3));
        signatures.emplace_back(trie.insert(s), s);
    }
    const std::vector<std::uint8_t> accepted = evaluate(trie, dfas);
    ASSERT_EQ(accepted.size(), trie.size() * dfas.size());
    for (const auto& [node, signature] : signatures) {
        for (std::size_t e = 0; e < dfas.size(); ++e) {
            EXPECT_EQ(bool(accepted[node * dfas.size() + e]), dfas[e]->accepts(signature));
        }
    }
}

}  // namespace
}  // namespace lpe
