// Russian roulette's start as a render setting: the expected image is the same at every start
// (statistical, against closed-form answers), the start changes only the paths past it (exact,
// in the path log), and the log records it, reads it back and refuses to merge other starts.
#include "test_scenes.h"

#include "lpe/path_log.h"
#include "render/integrator.h"
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

namespace lpe::render {
namespace {

// 4 standard errors of the render's own pixel spread: a false alarm about once in 16 000 checks,
// and this test makes 24.
constexpr double kSigmas = 4.0;

std::vector<AovRequest> requests(const std::vector<std::pair<std::string, std::string>>& list) {
    std::vector<AovRequest> out;
    for (const auto& [name, expression] : list) {
        out.push_back({name, CompiledExpression::compile(expression).value()});
    }
    return out;
}

// Inside a closed sphere of uniform emission E = 1 and albedo a = 1/2, the light of the paths
// with k bounces is a^k E; the throughput halves at every bounce, so roulette (q = throughput,
// at most 0.95) ends about half the paths at each vertex from its start on: a start that biased
// the estimate would move these means by far more than the bound.
TEST(RouletteStartTest, EveryStartGivesTheSameExpectedImage) {
    const Scene scene = testing::make_emissive_sphere();
    const std::vector<AovRequest> aovs = requests({{"one", "C<RD>O"},
                                                   {"two", "C<RD><RD>O"},
                                                   {"four", "C<RD>{4}O"},
                                                   {"six", "C<RD>{6}O"},
                                                   {"deep", "C<RD>{3,}O"}});
    const std::vector<double> expected = {0.5, 0.25, 0.0625, 1.0 / 64, 0.25 - 1.0 / 64};
    for (int start : {1, 2, 4, 7}) {  // 7 = max depth + 1: no roulette
        RenderSettings s;
        s.width = s.height = 24;
        s.sample_end = 64;
        s.max_depth = 6;
        s.roulette_start = start;
        Expected<RenderedFrame> frame = render(scene, s, aovs, {});
        ASSERT_TRUE(frame.has_value());
        const std::string what = "roulette from vertex " + std::to_string(start);
        for (std::size_t a = 0; a <= aovs.size(); ++a) {
            const int aov = a == aovs.size() ? -1 : int(a);
            const double want = aov < 0 ? 2.0 - std::pow(0.5, 6) : expected[a];
            const testing::ImageMean mean = testing::image_mean(*frame, aov);
            EXPECT_NEAR(mean.mean, want, kSigmas * mean.standard_error + 1e-6)
                << what << ", " << (aov < 0 ? "beauty" : aovs[a].name) << " (standard error "
                << mean.standard_error << ")";
        }
        EXPECT_EQ(frame->invalid, 0u) << what;
    }
}

TEST(RouletteStartTest, StartBelowOneIsRefused) {
    RenderSettings s = testing::small_room_settings();
    s.roulette_start = 0;
    Expected<RenderedFrame> frame = render(testing::make_room(), s, {}, {});
    ASSERT_FALSE(frame.has_value());
    EXPECT_NE(frame.errors().front().message.find("1 or more"), std::string::npos);
}

// Per pixel, each key's sum, by the key's bytes (the two logs number their keys differently).
std::vector<std::map<std::string, LogValue>> sums_by_key(const PathLog& log) {
    std::vector<std::map<std::string, LogValue>> pixels(log.info.window_pixels());
    for (std::size_t p = 0; p < pixels.size(); ++p) {
        for (std::uint64_t e = log.offsets[p]; e < log.offsets[p + 1]; ++e) {
            pixels[p][encode_key(log.keys[log.entry_keys[e]])] = log.entry_values[e];
        }
    }
    return pixels;
}

PathLog room_log(int roulette_start) {
    RenderSettings s = testing::small_room_settings();
    s.sample_end = 16;
    s.log_prefix_length = 6;
    s.roulette_start = roulette_start;
    return testing::render_room(s).log;
}

// Roulette at vertex N draws its number after everything a path of fewer than N scattering
// vertices contributes, so those keys hold the same sums, bit for bit, at every later start;
// longer paths survive more often, so the log has more entries.
TEST(RouletteStartTest, StartChangesOnlyTheLongerPathsOfTheLog) {
    const std::vector<int> starts = {1, 3, 5, 9};  // 9 = max depth + 1: no roulette
    std::vector<PathLog> logs;
    for (int start : starts) {
        logs.push_back(room_log(start));
        EXPECT_EQ(logs.back().info.roulette_start, start);
    }
    for (std::size_t i = 0; i + 1 < logs.size(); ++i) {
        EXPECT_LT(logs[i].entry_keys.size(), logs[i + 1].entry_keys.size())
            << "roulette from vertex " << starts[i] << " against " << starts[i + 1];
        const auto early = sums_by_key(logs[i]), late = sums_by_key(logs[i + 1]);
        std::size_t compared = 0, differ = 0;
        for (std::size_t p = 0; p < early.size(); ++p) {
            for (const auto& [bytes, value] : early[p]) {
                PathKey key;
                ASSERT_TRUE(decode_key(bytes, key));
                if (!key.exact() || int(key.prefix.size()) >= starts[i]) {
                    continue;
                }
                ++compared;
                const auto found = late[p].find(bytes);
                differ += found == late[p].end() || found->second.r != value.r
                                  || found->second.g != value.g || found->second.b != value.b
                              ? 1
                              : 0;
            }
        }
        EXPECT_EQ(differ, 0u) << "of " << compared << " entries of paths shorter than vertex "
                              << starts[i];
        if (starts[i] > 1) {
            EXPECT_GT(compared, 0u);
        }
    }
}

TEST(RouletteStartTest, LogRecordsTheStartAndReadsItBack) {
    for (int start : {2, 5, 9}) {
        const PathLog log = room_log(start);
        const std::string file =
            ::testing::TempDir() + "roulette_" + std::to_string(start) + ".lpl";
        ASSERT_TRUE(write_path_log(log, file).empty());
        Expected<PathLog> read = read_path_log(file);
        ASSERT_TRUE(read.has_value()) << read.errors().front().message;
        EXPECT_EQ(read->info.roulette_start, start);
        std::remove(file.c_str());
    }
    // A start past the deepest vertex is no roulette, stated as max depth + 1.
    RenderSettings s = testing::small_room_settings();
    s.log_prefix_length = 2;
    s.max_depth = 3;
    EXPECT_EQ(testing::render_room(s).log.info.roulette_start, 4);
    // Every version-1 log predates roulette from vertex 5: rendered from vertex 3.
    Expected<PathLog> v1 =
        read_path_log(std::string(LPE_SOURCE_DIR) + "/tests/unit/render/data/cornell_12x20_v1.lpl");
    ASSERT_TRUE(v1.has_value()) << v1.errors().front().message;
    EXPECT_EQ(v1->info.roulette_start, kVersion1RouletteStart);
    Expected<PathLog> v2 =
        read_path_log(std::string(LPE_SOURCE_DIR) + "/tests/unit/render/data/cornell_12x20_v2.lpl");
    ASSERT_TRUE(v2.has_value()) << v2.errors().front().message;
    EXPECT_EQ(v2->info.roulette_start, kUnstatedRouletteStart);
}

TEST(RouletteStartTest, MergeRefusesOtherStarts) {
    RenderSettings a = testing::small_room_settings(), b = a;
    a.log_prefix_length = b.log_prefix_length = 3;
    b.sample_begin = 8;
    b.sample_end = 16;
    b.roulette_start = 3;
    Expected<PathLog> merged =
        merge_path_logs({testing::render_room(a).log, testing::render_room(b).log});
    ASSERT_FALSE(merged.has_value());
    EXPECT_NE(merged.errors().front().message.find("Russian roulette start"), std::string::npos);
    b.roulette_start = a.roulette_start;
    EXPECT_TRUE(merge_path_logs({testing::render_room(a).log, testing::render_room(b).log}));
}

}  // namespace
}  // namespace lpe::render
