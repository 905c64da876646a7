// Where a render's energy goes between a set of AOVs, on a log built by hand whose every share
// is known: overlaps per pair of AOVs, gaps per witness and the heaviest gap keys.
#include "comp/checks.h"
#include "lpe/path_notation.h"

#include <gtest/gtest.h>

namespace lpe::comp {
namespace {

KindId kind(PathLogInfo& info, const char* vertex) {
    return info.kinds.intern(parse_vertex(vertex).value()).value();
}

Path path(const char* text) {
    return parse_path(text).value();
}

// Two pixels, K = 1. Pixel 0: C R:D L (1) and C O (0.5); pixel 1: C L (2), a long gap
// C R:D R:D R:D O (0.25, an inexact key) and C B (4). Grey values, so luminance is the value.
PathLog hand_built_log() {
    PathLog log;
    log.info.width = 2, log.info.height = 1;
    log.info.x1 = 2, log.info.y1 = 1;
    log.info.prefix_length = 1;
    log.info.camera = kind(log.info, "C");
    const KindId rd = kind(log.info, "R:D"), light = kind(log.info, "L:o=key");
    const KindId glow = kind(log.info, "O"), sky = kind(log.info, "B");
    const KindId bounces[] = {rd, rd, rd};
    log.keys = {make_key(bounces, 1, light, 1), make_key(bounces, 0, glow, 1),
                make_key(bounces, 0, light, 1), make_key(bounces, 3, glow, 1),
                make_key(bounces, 0, sky, 1)};
    log.offsets = {0, 2, 5};
    log.entry_keys = {0, 1, 2, 3, 4};
    log.entry_values = {{1, 1, 1}, {0.5f, 0.5f, 0.5f}, {2, 2, 2}, {0.25f, 0.25f, 0.25f}, {4, 4, 4}};
    log.alpha = {1, 1};
    return log;
}

EnergyReport report_for(const PathLog& log, const std::vector<const char*>& aovs) {
    std::vector<CompiledExpression> compiled;
    for (const char* a : aovs) {
        compiled.push_back(CompiledExpression::compile(a).value());
    }
    return energy_report(log, compiled, CompiledExpression::compile("C.*").value());
}

TEST(EnergyReportTest, EachOverlapAndGapCarriesItsShare) {
    const PathLog log = hand_built_log();
    const EnergyReport r = report_for(log, {"C<RD>L", "C<RD>.*L", "CL"});
    EXPECT_DOUBLE_EQ(r.universe, 7.75);
    EXPECT_DOUBLE_EQ(r.overlap, 1.0);
    EXPECT_DOUBLE_EQ(r.gap, 4.75);
    EXPECT_DOUBLE_EQ(r.ambiguous, 0.0);
    // Only the first two AOVs share a key, symmetrically.
    EXPECT_DOUBLE_EQ(r.overlap_between(0, 1), 1.0);
    EXPECT_DOUBLE_EQ(r.overlap_between(1, 0), 1.0);
    EXPECT_DOUBLE_EQ(r.overlap_between(0, 2), 0.0);
    EXPECT_DOUBLE_EQ(r.overlap_between(1, 2), 0.0);
    // Witnesses: a gap's own key, the shared key as an overlap (not as a gap), a path whose
    // vertex the render never produced, and a path the log holds no entry of.
    EXPECT_DOUBLE_EQ(r.witness_energy(log, path("C O"), KeyFate::Gap), 0.5);
    EXPECT_DOUBLE_EQ(r.witness_energy(log, path("C B"), KeyFate::Gap), 4.0);
    EXPECT_DOUBLE_EQ(r.witness_energy(log, path("C R:D L:o=key"), KeyFate::Gap), 0.0);
    EXPECT_DOUBLE_EQ(r.witness_energy(log, path("C R:D L:o=key"), KeyFate::Overlap), 1.0);
    EXPECT_DOUBLE_EQ(r.witness_energy(log, path("C T:S O"), KeyFate::Gap), 0.0);
    EXPECT_DOUBLE_EQ(r.witness_energy(log, path("C R:D O"), KeyFate::Gap), 0.0);
    // A longer path shares its inexact key with every signature of that key.
    EXPECT_DOUBLE_EQ(r.witness_energy(log, path("C R:D R:D R:D O"), KeyFate::Gap), 0.25);
    // The heaviest gaps, heaviest first, however many are asked for.
    EXPECT_EQ(r.heaviest(KeyFate::Gap, 2), (std::vector<std::size_t>{4, 1}));
    EXPECT_EQ(r.heaviest(KeyFate::Gap, 9), (std::vector<std::size_t>{4, 1, 3}));
    EXPECT_EQ(r.heaviest(KeyFate::Overlap, 9), (std::vector<std::size_t>{0}));
    EXPECT_TRUE(r.heaviest(KeyFate::Ambiguous, 9).empty());
}

TEST(EnergyReportTest, APartitionHasNoOverlapOrGapEnergy) {
    const PathLog log = hand_built_log();
    const EnergyReport r = report_for(log, {"C<RD>L", "CL", "C.*[OB]"});
    EXPECT_DOUBLE_EQ(r.overlap + r.gap + r.ambiguous, 0.0);
    EXPECT_TRUE(r.heaviest(KeyFate::Gap, 3).empty());
    EXPECT_LE(r.sum.max_relative_error, 1e-7);
}

}  // namespace
}  // namespace lpe::comp
