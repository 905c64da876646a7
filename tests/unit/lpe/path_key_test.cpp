// Tests of path keys: exact and summarised keys, their encoding, and certified verdicts.
#include "lpe/path_key.h"

#include "lpe/path_notation.h"

#include <gtest/gtest.h>

namespace lpe {
namespace {

// A small kind table: 0 C, 1 R:D, 2 R:G, 3 T:S, 4 R:D:o=1, 5 L, 6 B.
struct Kinds {
    VertexKindTable table;
    Kinds() {
        for (const char* v : {"C", "R:D", "R:G", "T:S", "R:D:o=1", "L", "B"}) {
            table.intern(parse_vertex(v).value());
        }
    }
};

Verdict verdict(const char* expression, const PathKey& key) {
    static const Kinds kinds;
    const CompiledExpression e = CompiledExpression::compile(expression).value();
    const KindDfa dfa = e.bind(kinds.table);
    KeyEvaluator evaluator(dfa, 0);
    return evaluator.verdict(key);
}

PathKey key_of(std::vector<KindId> scattering, KindId emitter, int k) {
    return make_key(scattering.data(), scattering.size(), emitter, k);
}

TEST(PathKeyTest, ShortSignaturesAreExact) {
    const PathKey key = key_of({1, 2}, 5, 1);  // n = 2 <= K + 1
    EXPECT_TRUE(key.exact());
    EXPECT_EQ(key.prefix, (std::vector<KindId>{1, 2}));
    const PathKey zero = key_of({}, 6, 0);
    EXPECT_TRUE(zero.exact());
}

TEST(PathKeyTest, LongSignaturesKeepPrefixSetLengthAndLast) {
    const PathKey key = key_of({1, 2, 3, 2, 3, 4}, 5, 2);
    EXPECT_FALSE(key.exact());
    EXPECT_EQ(key.prefix, (std::vector<KindId>{1, 2}));
    EXPECT_EQ(key.middle, (std::vector<KindId>{2, 3}));
    EXPECT_EQ(key.middle_length, 3);
    EXPECT_EQ(key.last, 4);
    EXPECT_EQ(key.emitter, 5);
    // Reordering the middle gives the same key.
    EXPECT_EQ(key, key_of({1, 2, 2, 3, 3, 4}, 5, 2));
}

TEST(PathKeyTest, EncodingRoundTripsAndRejectsGarbage) {
    for (const PathKey& key :
         {key_of({1, 2, 3, 2, 3, 4}, 5, 2), key_of({}, 6, 3), key_of({3, 3}, 5, 0)}) {
        PathKey back;
        ASSERT_TRUE(decode_key(encode_key(key), back));
        EXPECT_EQ(back, key);
    }
    PathKey ignored;
    const std::string bytes = encode_key(key_of({1, 2, 3, 2, 3, 4}, 5, 2));
    EXPECT_FALSE(decode_key(bytes.substr(0, bytes.size() - 1), ignored));
    EXPECT_FALSE(decode_key(bytes + "x", ignored));
    EXPECT_FALSE(decode_key("", ignored));
}

TEST(PathKeyTest, EncodingASignatureDirectlyEqualsEncodingItsKey) {
    std::vector<KindId> scratch;
    std::string direct;
    for (const std::vector<KindId>& s : std::vector<std::vector<KindId>>{
             {}, {1}, {1, 2}, {1, 2, 3}, {1, 2, 3, 2, 3, 4}, {3, 3, 3, 3, 3, 3, 3, 3, 1}}) {
        for (int k = 0; k < 5; ++k) {
            encode_signature_key(s.data(), s.size(), 5, k, scratch, direct);
            EXPECT_EQ(direct, encode_key(make_key(s.data(), s.size(), 5, k))) << "k " << k;
        }
    }
}

TEST(PathKeyTest, VerdictsOnExactKeysFollowTheAutomaton) {
    EXPECT_EQ(verdict("C<RD>L", key_of({1}, 5, 2)), Verdict::Yes);
    EXPECT_EQ(verdict("C<RD>L", key_of({2}, 5, 2)), Verdict::No);
    EXPECT_EQ(verdict("C.'1'.*", key_of({4, 1}, 6, 2)), Verdict::Yes);
}

TEST(PathKeyTest, SummarisedKeysAreCertainWhenTheMiddleCannotMatter) {
    const PathKey deep = key_of({1, 2, 3, 2, 3, 1}, 6, 1);  // C R:D | {R:G, T:S} x4 | R:D B
    EXPECT_EQ(verdict("C<RD>.*B", deep), Verdict::Yes);
    EXPECT_EQ(verdict("C<RD>.*L", deep), Verdict::No);
    EXPECT_EQ(verdict("C<RD>(.+L|.*[OB])", deep), Verdict::Yes);
    EXPECT_EQ(verdict("C.*<RD>B", deep), Verdict::Yes);    // the exact last vertex decides
    EXPECT_EQ(verdict("C<RD>.{5}B", deep), Verdict::Yes);  // the length is exact
    EXPECT_EQ(verdict("C<RD>.{4}B", deep), Verdict::No);
    EXPECT_EQ(verdict("C<RD>[^'1']+B", deep), Verdict::No);  // the last vertex has label 1? no: R:D
    EXPECT_EQ(verdict("C.*'1'.*", deep), Verdict::No);       // no kind in the key carries label 1
}

TEST(PathKeyTest, OrderInsideTheMiddleIsAmbiguous) {
    const PathKey deep = key_of({1, 2, 3, 2, 3, 1}, 6, 1);
    // Which of the middle kinds comes second is not kept.
    EXPECT_EQ(verdict("C<RD><RG>.*B", deep), Verdict::Ambiguous);
    EXPECT_EQ(verdict("C.{3}<TS>.*B", deep), Verdict::Ambiguous);
    // A larger K keeps it.
    EXPECT_EQ(verdict("C<RD><RG>.*B", key_of({1, 2, 3, 2, 3, 1}, 6, 2)), Verdict::Yes);
}

TEST(PathKeyTest, EveryMiddleKindOccurs) {
    // Middle {R:G, T:S} of length 2 is exactly one R:G and one T:S, so "no T:S in the middle"
    // is certainly false, and "exactly one T:S" certainly true.
    const PathKey key = key_of({1, 2, 3, 1}, 6, 1);
    EXPECT_EQ(verdict("C<RD><RG>+<RD>B", key), Verdict::No);
    EXPECT_EQ(verdict("C<RD>R*<TS>R*<RD>B", key), Verdict::Yes);
}

}  // namespace
}  // namespace lpe
