// Tests of static analysis: the identities V-Ray's page states hold symbolically, and every
// overlap, gap and difference comes with its shortest witness path.
#include "lpe/analysis.h"

#include "lpe/parser.h"
#include "lpe/path_notation.h"

#include <gtest/gtest.h>

namespace lpe {
namespace {

Expression parsed(const std::string& source) {
    Expected<Expression> e = parse_expression(source);
    EXPECT_TRUE(e.has_value()) << source;
    return e ? std::move(e).value() : Expression{};
}

EquivalenceResult compare(const std::string& a, const std::string& b) {
    Expected<EquivalenceResult> r = compare_expressions(parsed(a), parsed(b));
    EXPECT_TRUE(r.has_value());
    return r ? *r : EquivalenceResult{};
}

PartitionReport partition(const std::vector<std::pair<std::string, std::string>>& aovs,
                          const std::string& universe = "C.*") {
    std::vector<NamedExpression> named;
    for (const auto& [name, source] : aovs) {
        named.push_back({name, parsed(source)});
    }
    Expected<PartitionReport> report = check_partition(named, parsed(universe));
    EXPECT_TRUE(report.has_value());
    return report ? *report : PartitionReport{};
}

TEST(AnalysisTest, LightingAndGiMakeEverythingDiffuseFirst) {
    EXPECT_TRUE(compare("C<RD>L|C<RD>(.+L|.*[OB])", "C<RD>.*").equivalent);
    const PartitionReport r =
        partition({{"lighting", "C<RD>L"}, {"gi", "C<RD>(.+L|.*[OB])"}}, "C<RD>.*");
    EXPECT_TRUE(r.partitions());
}

TEST(AnalysisTest, TheThreeGiSourcesPartitionGi) {
    const PartitionReport r = partition(
        {{"gi_lights", "C<RD>.+L"}, {"gi_emissive", "C<RD>.*O"}, {"gi_environment", "C<RD>.*B"}},
        "C<RD>(.+L|.*[OB])");
    EXPECT_TRUE(r.partitions());
    EXPECT_TRUE(compare("(C<RD>.+L)|(C<RD>.*O)|(C<RD>.*B)", "C<RD>(.+L|.*[OB])").equivalent);
}

TEST(AnalysisTest, BeautyWithoutCoatPlusCoatIsTheBeauty) {
    EXPECT_TRUE(partition({{"beauty_no_coat", "(C.*)-(C.'mcoat'.*)"}, {"coat_all", "C.'mcoat'.*"}})
                    .partitions());
    EXPECT_TRUE(partition({{"not_m1", "C.[^'m1'].*"}, {"m1", "C.'m1'.*"}}).partitions());
    EXPECT_TRUE(partition({{"cube", "C<RD'cube'>L"}, {"rest", "(C<RD>L)-(C<RD'cube'>L)"}}, "C<RD>L")
                    .partitions());
    EXPECT_TRUE(partition({{"no_env", "C<RD>(.+L|.*[OB])-(C<RD>.*B)"}, {"env", "C<RD>.*B"}},
                          "C<RD>(.+L|.*[OB])")
                    .partitions());
}

TEST(AnalysisTest, GapsComeWithTheirShortestPaths) {
    const PartitionReport r = partition({{"lighting", "C<RD>L"}, {"gi", "C<RD>(.+L|.*[OB])"}});
    EXPECT_TRUE(r.disjoint());
    ASSERT_EQ(r.gaps.size(), 3u);
    EXPECT_EQ(format_path(r.gaps[0]), "C L");
    EXPECT_EQ(format_path(r.gaps[1]), "C O");
    EXPECT_EQ(format_path(r.gaps[2]), "C B");
}

TEST(AnalysisTest, OverlapsComeWithTheirShortestPaths) {
    const PartitionReport r =
        partition({{"all", "C.*"}, {"direct", "C<RD>L"}, {"sss", "C<TD>.+L"}});
    ASSERT_EQ(r.overlaps.size(), 2u);
    EXPECT_EQ(r.overlaps[0].first, 0u);
    EXPECT_EQ(r.overlaps[0].second, 1u);
    EXPECT_EQ(format_path(r.overlaps[0].witness), "C R:D L");
    EXPECT_EQ(format_path(r.overlaps[1].witness), "C T:D R:D L");
    EXPECT_TRUE(r.covers());
}

TEST(AnalysisTest, VRayRenderElementsLeaveGaps) {
    // V-Ray's reflection and refraction elements end at lights only: emissive and environment
    // reflections fall through. The analysis finds that without a render.
    const PartitionReport r = partition({{"self_illumination", "C[OL]"},
                                         {"background", "CB"},
                                         {"lighting", "C<RD>L"},
                                         {"gi", "C<RD>(.+L|.*[OB])"},
                                         {"specular", "C<R[GS]>L"},
                                         {"reflection", "C<R[GS]>.+L"},
                                         {"refraction", "C<T[GS]>.+L"},
                                         {"sss", "C<TD>.+L"}});
    EXPECT_TRUE(r.disjoint());
    ASSERT_FALSE(r.gaps.empty());
    EXPECT_EQ(format_path(r.gaps[0]), "C R:G O");
}

TEST(AnalysisTest, AovsOutsideTheUniverseAndEmptyAovs) {
    const PartitionReport r =
        partition({{"lighting", "C<RD>L"}, {"bg", "CB"}, {"never", "RC.*"}}, "C<RD>L");
    ASSERT_EQ(r.outside.size(), 1u);
    EXPECT_EQ(r.outside[0].aov, 1u);
    EXPECT_EQ(format_path(r.outside[0].witness), "C B");
    ASSERT_EQ(r.empty_aovs.size(), 1u);
    EXPECT_EQ(r.empty_aovs[0], 2u);
    EXPECT_FALSE(r.partitions());
}

TEST(AnalysisTest, EquivalenceAndItsCounterexamples) {
    EXPECT_TRUE(compare("CRL", "C<R.>L").equivalent);
    EXPECT_TRUE(compare("C[OB]", "CO|CB").equivalent);
    EXPECT_TRUE(compare("C.*", "^(RL)").equivalent);  // inside well-formed paths
    EXPECT_TRUE(compare("C.*", "C.*L|C.*O|C.*B").equivalent);
    EXPECT_TRUE(compare("C.'1'.*", "C<..'1'>.*").equivalent);
    EXPECT_TRUE(compare("(C.*)-(C.*)", "^(C.*)").equivalent);
    const EquivalenceResult r = compare("C<RD>.+L", "C<RD>.*L");
    EXPECT_FALSE(r.equivalent);
    EXPECT_FALSE(r.only_in_first.has_value());
    ASSERT_TRUE(r.only_in_second.has_value());
    EXPECT_EQ(format_path(*r.only_in_second), "C R:D L");
}

TEST(AnalysisTest, MaterialLabelsCollideWithObjectLabels) {
    // 'm1' matches material 1 and an object labelled m1 alike: both are the same letter class,
    // and the witness shows the material reading.
    const Expression e = parsed("C<RD'm1'>L");
    Expected<Analyzer> a = Analyzer::create({&e.root});
    ASSERT_TRUE(a.has_value());
    const std::vector<Path> paths = a->shortest_paths(a->language(0), 2);
    ASSERT_EQ(paths.size(), 1u);
    EXPECT_EQ(format_path(paths[0]), "C R:D:m=1 L");
    EXPECT_TRUE(compare("C<RD'm1'>L", "C<RD>'m1'L").equivalent);
    EXPECT_FALSE(compare("C<RD'm1'>L", "C<RD'1'>L").equivalent);
}

TEST(AnalysisTest, CoatAndSheenOnlyOnSpecularReflections) {
    const Expression e = parsed("C<R[GS]'mcoat'>L");
    Expected<Analyzer> a = Analyzer::create({&e.root});
    ASSERT_TRUE(a.has_value());
    std::optional<Path> p = a->shortest_path(a->language(0));
    ASSERT_TRUE(p.has_value());
    EXPECT_EQ(format_path(*p), "C R:G:lobe=coat L");
}

TEST(AnalysisTest, AnalysisOverALogsVertexKinds) {
    VertexKindTable kinds;
    for (const char* v : {"C", "R:D:o=1", "R:D", "T:S", "L:o=key", "B"}) {
        kinds.intern(parse_vertex(v).value());
    }
    const Expression a = parsed("C.'1'.*");
    const Expression b = parsed("C.[^'1'].*");
    const Expression u = parsed("C.*");
    Expected<Analyzer> analyzer = Analyzer::create({&a.root, &b.root, &u.root}, kinds);
    ASSERT_TRUE(analyzer.has_value());
    Expected<std::optional<Path>> both = analyzer->overlap(0, 1);
    ASSERT_TRUE(both.has_value());
    EXPECT_FALSE(both->has_value());
    // In this log the only labelled kind is R:D:o=1; the unlabelled B is the simplest emitter.
    std::optional<Path> first = analyzer->shortest_path(analyzer->language(0));
    ASSERT_TRUE(first.has_value());
    EXPECT_EQ(format_path(*first), "C R:D:o=1 B");
}

}  // namespace
}  // namespace lpe
