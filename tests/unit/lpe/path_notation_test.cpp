// Tests of the debug path notation: parsing, printing, and errors with positions.
#include "lpe/path_notation.h"

#include <gtest/gtest.h>

namespace lpe {
namespace {

TEST(PathNotationTest, ParsesTheDesignExample) {
    const char* text = "C R:D:o=floor:m=wood T:S R:G:m=car:lobe=coat L:o=key";
    Expected<Path> path = parse_path(text);
    ASSERT_TRUE(path.has_value()) << path.errors().front().message;
    ASSERT_EQ(path->size(), 5u);
    EXPECT_EQ((*path)[1].event, EventType::Reflection);
    EXPECT_EQ((*path)[1].scatter, Scatter::Diffuse);
    EXPECT_EQ((*path)[1].object_label, "floor");
    EXPECT_EQ((*path)[1].material_label, "wood");
    EXPECT_EQ((*path)[2].scatter, Scatter::Singular);
    EXPECT_EQ((*path)[3].lobe, Lobe::Coat);
    EXPECT_EQ((*path)[4].object_label, "key");
    EXPECT_EQ(format_path(*path), text);
}

TEST(PathNotationTest, RoundTripsEveryField) {
    for (const char* text : {"C L", "C B", "C O:o=lamp:m=glow", "C T:s R:S:o=a L:o=sun:delta",
                             "C R:G:lobe=sheen V L", "C  R:D   L"}) {
        Expected<Path> path = parse_path(text);
        ASSERT_TRUE(path.has_value()) << text << ": " << path.errors().front().message;
        Expected<Path> again = parse_path(format_path(*path));
        ASSERT_TRUE(again.has_value());
        EXPECT_EQ(*path, *again) << text;
    }
}

TEST(PathNotationTest, RejectsMalformedPathsWithPositions) {
    struct Case {
        const char* text;
        std::size_t offset;
    };
    for (const Case& c : std::vector<Case>{
             {"", 0},                  // empty
             {"R:D L", 0},             // no camera
             {"C R:D", 5},             // no emitter at the end
             {"C L R:D L", 2},         // emitter in the middle
             {"C C L", 2},             // second camera
             {"C R L", 3},             // reflection without scattering
             {"C R:X L", 4},           // unknown scattering
             {"C L:D", 4},             // scattering on a light
             {"C X L", 2},             // unknown event
             {"C R:D:o=a:o=b L", 10},  // two object labels
             {"C R:D:lobe=gloss L", 11},
             {"C R:D:q=1 L", 6},
             {"C R:D:delta L", 6},  // delta on a reflection
             {"C R:D:o= L", 6},
         }) {
        Expected<Path> path = parse_path(c.text);
        ASSERT_FALSE(path.has_value()) << c.text;
        EXPECT_EQ(path.errors().front().kind, ErrorKind::BadPath);
        EXPECT_EQ(path.errors().front().span.offset, c.offset)
            << c.text << ": " << path.errors().front().message;
    }
}

}  // namespace
}  // namespace lpe

namespace lpe {
namespace {

TEST(PathNotationTest, KeysPrintAsPathsOrWithTheirOrderFreeMiddle) {
    VertexKindTable kinds;
    const KindId rd = kinds.intern(parse_vertex("R:D:o=floor").value()).value();
    const KindId ts = kinds.intern(parse_vertex("T:S").value()).value();
    const KindId light = kinds.intern(parse_vertex("L:o=key").value()).value();
    const KindId chain[] = {rd, ts, ts, rd, rd};
    EXPECT_EQ(format_key(make_key(chain, 2, light, 4), kinds), "C R:D:o=floor T:S L:o=key");
    EXPECT_EQ(format_key(make_key(chain, 5, light, 1), kinds),
              "C R:D:o=floor (3 vertices among R:D:o=floor, T:S) R:D:o=floor L:o=key");
    EXPECT_EQ(format_key(make_key(chain, 3, light, 1), kinds),
              "C R:D:o=floor (1 vertex of T:S) T:S L:o=key");
    // A path maps to the key it is logged under, for any K; a vertex the table lacks, to none.
    const Path path = parse_path("C R:D:o=floor T:S T:S R:D:o=floor R:D:o=floor L:o=key").value();
    for (int k = 0; k <= 6; ++k) {
        const std::optional<PathKey> key = key_of_path(path, kinds, k);
        ASSERT_TRUE(key.has_value());
        EXPECT_EQ(*key, make_key(chain, 5, light, k)) << "K = " << k;
    }
    EXPECT_FALSE(key_of_path(parse_path("C R:G L:o=key").value(), kinds, 2).has_value());
}

}  // namespace
}  // namespace lpe
