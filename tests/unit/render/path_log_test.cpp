// The path log end to end: AOVs evaluated from the log equal the render-time AOVs wherever the
// log certifies them, ambiguity is reported and resolved by a longer prefix, farm splits merge
// into the single render. The file itself is path_log_file_test.cpp's.
#include "lpe/path_log.h"

#include "test_scenes.h"

#include "lpe/presets.h"
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace lpe::render {
namespace {

std::vector<AovRequest> requests(const std::vector<std::string>& expressions) {
    std::vector<AovRequest> out;
    for (const std::string& e : expressions) {
        out.push_back({"aov" + std::to_string(out.size()), CompiledExpression::compile(e).value()});
    }
    return out;
}

RenderedFrame render_logged(int k, RenderSettings s, const std::vector<AovRequest>& aovs = {}) {
    s.log_prefix_length = k;
    return testing::render_room(s, aovs);
}

RenderSettings small() {
    return testing::small_room_settings();
}

// The expressions of the V-Ray page and the presets: at least 20.
std::vector<std::string> page_expressions() {
    std::vector<std::string> e = {"C.*L",
                                  "CRL",
                                  "CR.+L",
                                  "CR?L",
                                  "C<RD>L",
                                  "C<R[GS]>L",
                                  "C<RD'1'>L",
                                  "C<RD[^'1']>L",
                                  "C<RD>(.+L|.*[OB])",
                                  "C<T[GS]><RD>L",
                                  "C<T[GS]><T[GS]><RD>L",
                                  "C<T[GS]>+<RD>L",
                                  "C.'1'.*",
                                  "C.'cube'.*",
                                  "C.'m1'.*",
                                  "C.[^'m1'].*",
                                  "CR[^'1''2'].+L",
                                  "(C.*)-(C.'mcoat'.*)",
                                  "C<RD>.*O",
                                  "C<RD>.*B",
                                  "(C<RD>L)-(C<RD'cube'>L)",
                                  "C<TD>+L",
                                  "C<R[GS]'m1'>.'m1'+L",
                                  "CO",
                                  "C<RD>(.+L|.*[OB])-(C<RD>.*B)",
                                  "C<R[GS]'mcoat'>L",
                                  "C<R[GS]'msheen'>.+L"};
    for (const Preset& p : presets()) {
        e.emplace_back(p.expression);
    }
    return e;
}

void expect_equal_images(const std::vector<Rgb>& render_time,
                         const std::vector<LogValue>& from_log,
                         const PathLogInfo& info,
                         const std::string& what) {
    double worst = 0;
    for (int y = info.y0; y < info.y1; ++y) {
        for (int x = info.x0; x < info.x1; ++x) {
            const Rgb& a = render_time[std::size_t(y * info.width + x)];
            const LogValue& b =
                from_log[std::size_t((y - info.y0) * info.window_width() + (x - info.x0))];
            const float scale = std::max(1.0f, a.max_component());
            worst = std::max({worst, double(std::abs(a.r - b.r) / scale),
                              double(std::abs(a.g - b.g) / scale),
                              double(std::abs(a.b - b.b) / scale)});
        }
    }
    EXPECT_LT(worst, 1e-5) << what;
}

TEST(PathLogTest, CertifiedAovsEqualTheRenderTimeAovs) {
    const std::vector<std::string> expressions = page_expressions();
    const RenderedFrame f = render_logged(4, small(), requests(expressions));
    std::size_t exact = 0;
    for (std::size_t i = 0; i < expressions.size(); ++i) {
        const LogAov aov = evaluate_log(f.log, CompiledExpression::compile(expressions[i]).value());
        if (!aov.exact()) {
            continue;
        }
        ++exact;
        expect_equal_images(f.aovs[i], aov.image, f.log.info, expressions[i]);
    }
    EXPECT_GE(exact, 20u);
    // The beauty is every entry.
    std::vector<Rgb> beauty = f.beauty;
    expect_equal_images(beauty, log_beauty(f.log), f.log.info, "beauty");
}

TEST(PathLogTest, WithKAtTheMaxDepthEveryAovIsCertified) {
    const std::vector<std::string> expressions = page_expressions();
    RenderSettings s = small();
    s.max_depth = 5;
    const RenderedFrame f = render_logged(5, s, requests(expressions));
    for (const PathKey& key : f.log.keys) {
        EXPECT_TRUE(key.exact());
    }
    for (std::size_t i = 0; i < expressions.size(); ++i) {
        const LogAov aov = evaluate_log(f.log, CompiledExpression::compile(expressions[i]).value());
        EXPECT_TRUE(aov.exact()) << expressions[i];
        expect_equal_images(f.aovs[i], aov.image, f.log.info, expressions[i]);
    }
}

TEST(PathLogTest, OrderDependentDeepPatternsAreReportedAndResolvedByALongerPrefix) {
    const char* deep = "C.{3}<TS><RD>L";
    RenderSettings s = small();
    s.sample_end = 16;
    const RenderedFrame short_prefix = render_logged(1, s, requests({deep}));
    const LogAov ambiguous =
        evaluate_log(short_prefix.log, CompiledExpression::compile(deep).value());
    EXPECT_FALSE(ambiguous.exact());
    EXPECT_GT(ambiguous.ambiguous_luminance, 0.0);
    const RenderedFrame long_prefix = render_logged(5, s, requests({deep}));
    const LogAov resolved =
        evaluate_log(long_prefix.log, CompiledExpression::compile(deep).value());
    EXPECT_TRUE(resolved.exact());
    expect_equal_images(long_prefix.aovs[0], resolved.image, long_prefix.log.info, deep);
}

TEST(PathLogTest, SampleRangesMergeIntoTheSingleRender) {
    RenderSettings all = small(), first = small(), second = small();
    all.sample_end = 16;
    first.sample_end = 8;
    second.sample_begin = 8;
    second.sample_end = 16;
    const RenderedFrame f = render_logged(3, all);
    Expected<PathLog> merged =
        merge_path_logs({render_logged(3, first).log, render_logged(3, second).log});
    ASSERT_TRUE(merged.has_value()) << merged.errors().front().message;
    EXPECT_EQ(merged->info.sample_begin, 0);
    EXPECT_EQ(merged->info.sample_end, 16);
    expect_equal_images(f.beauty, log_beauty(*merged), merged->info, "merged beauty");
    const CompiledExpression gi = CompiledExpression::compile("C<RD>(.+L|.*[OB])").value();
    const LogAov whole = evaluate_log(f.log, gi), parts = evaluate_log(*merged, gi);
    ASSERT_EQ(whole.image.size(), parts.image.size());
    for (std::size_t p = 0; p < whole.image.size(); ++p) {
        EXPECT_NEAR(whole.image[p].g, parts.image[p].g, 1e-5f * std::max(1.0f, whole.image[p].g));
    }
}

TEST(PathLogTest, CropsMergeIntoTheFullFrame) {
    const RenderedFrame full = render_logged(3, small());
    std::vector<PathLog> parts;
    for (const Crop& c :
         {Crop{0, 0, 16, 12}, Crop{16, 0, 32, 12}, Crop{0, 12, 16, 24}, Crop{16, 12, 32, 24}}) {
        RenderSettings s = small();
        s.crop = c;
        parts.push_back(render_logged(3, s).log);
    }
    Expected<PathLog> merged = merge_path_logs(parts);
    ASSERT_TRUE(merged.has_value()) << merged.errors().front().message;
    EXPECT_EQ(merged->info.window_pixels(), full.log.info.window_pixels());
    expect_equal_images(full.beauty, log_beauty(*merged), merged->info, "merged crops");
}

TEST(PathLogTest, MismatchedShotsAreRefused) {
    RenderSettings a = small(), b = small();
    b.sample_begin = 8;
    b.sample_end = 16;
    const PathLog first = render_logged(3, a).log;
    PathLog other_k = render_logged(2, b).log;
    Expected<PathLog> merged = merge_path_logs({first, other_k});
    ASSERT_FALSE(merged.has_value());
    EXPECT_NE(merged.errors().front().message.find("prefix length K"), std::string::npos);
    Expected<PathLog> overlapping = merge_path_logs({first, first});
    ASSERT_FALSE(overlapping.has_value());
    EXPECT_NE(overlapping.errors().front().message.find("overlap"), std::string::npos);
    // Disjoint samples of another sample pattern: not the log one render would have written.
    RenderSettings independent = b;
    independent.sampler = SamplerKind::Independent;
    Expected<PathLog> other_sampler = merge_path_logs({first, render_logged(3, independent).log});
    ASSERT_FALSE(other_sampler.has_value());
    EXPECT_NE(other_sampler.errors().front().message.find("sampler"), std::string::npos);
}

TEST(PathLogTest, SamplerIsRecordedAndReadBack) {
    for (SamplerKind kind : {SamplerKind::Sobol, SamplerKind::Independent}) {
        RenderSettings s = small();
        s.sampler = kind;
        const PathLog log = render_logged(3, s).log;
        EXPECT_EQ(log.info.sampler, sampler_name(kind));
        const std::string file = ::testing::TempDir() + "sampler_" + sampler_name(kind) + ".lpl";
        ASSERT_TRUE(write_path_log(log, file).empty());
        Expected<PathLog> read = read_path_log(file);
        ASSERT_TRUE(read.has_value()) << read.errors().front().message;
        EXPECT_EQ(read->info.sampler, sampler_name(kind));
        std::remove(file.c_str());
    }
}

}  // namespace
}  // namespace lpe::render
