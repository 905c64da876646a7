// The .lpl file (docs/pathlog.md 3): what is written reads back exactly, neither the bytes
// written nor the log read depend on thread counts, version-1 files written by earlier renders
// still read, and every truncated or damaged file is refused.
#include "progress_record.h"
#include "test_scenes.h"

#include "lpe/path_log.h"
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

namespace lpe::render {
namespace {

// A version-1 log written by lpe-render before version 2 existed (commit 4ae41c7):
//   lpe-render examples/cornell/cornell.gltf --res 64x64 --crop 26,14,38,34 --spp 4
//       --threads 1 -q --log cornell_12x20_v1.lpl
// Two bands (16 rows and 4). Its figures below come from lpe-comp info of that commit and from
// bench/log_size/lpl.py, the independent reader.
const std::string kVersionOneLog =
    std::string(LPE_SOURCE_DIR) + "/tests/unit/render/data/cornell_12x20_v1.lpl";

RenderedFrame render_logged(RenderSettings s) {
    s.log_prefix_length = 3;
    return testing::render_room(s);
}

std::string temporary_path(const std::string& name) {
    return (std::filesystem::temp_directory_path() / ("lpe_path_log_file_test_" + name)).string();
}

std::string file_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool same_bits(float a, float b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

// Equal to the bit: the tables, every entry and every coverage.
void expect_same_log(const PathLog& a, const PathLog& b) {
    EXPECT_EQ(a.info.x0, b.info.x0);
    EXPECT_EQ(a.info.y1, b.info.y1);
    EXPECT_EQ(a.info.sample_end, b.info.sample_end);
    EXPECT_EQ(a.info.prefix_length, b.info.prefix_length);
    EXPECT_EQ(a.info.camera, b.info.camera);
    EXPECT_EQ(a.info.kinds.kinds(), b.info.kinds.kinds());
    EXPECT_TRUE(a.keys == b.keys);
    EXPECT_EQ(a.offsets, b.offsets);
    EXPECT_EQ(a.entry_keys, b.entry_keys);
    ASSERT_EQ(a.entry_values.size(), b.entry_values.size());
    std::size_t differ = 0;
    for (std::size_t e = 0; e < a.entry_values.size(); ++e) {
        const LogValue &u = a.entry_values[e], &v = b.entry_values[e];
        differ += !same_bits(u.r, v.r) || !same_bits(u.g, v.g) || !same_bits(u.b, v.b);
    }
    EXPECT_EQ(differ, 0u) << "entries whose values differ";
    ASSERT_EQ(a.alpha.size(), b.alpha.size());
    for (std::size_t p = 0; p < a.alpha.size(); ++p) {
        EXPECT_TRUE(same_bits(a.alpha[p], b.alpha[p])) << "pixel " << p;
    }
}

void expect_keys_increase_in_every_pixel(const PathLog& log) {
    for (std::size_t p = 0; p + 1 < log.offsets.size(); ++p) {
        for (std::uint64_t e = log.offsets[p]; e + 1 < log.offsets[p + 1]; ++e) {
            ASSERT_LT(log.entry_keys[e], log.entry_keys[e + 1]) << "pixel " << p;
        }
    }
}

TEST(PathLogFileTest, WrittenLogsReadBackExactly) {
    const RenderedFrame f = render_logged(testing::small_room_settings());
    expect_keys_increase_in_every_pixel(f.log);
    const std::string path = temporary_path("round_trip.lpl");
    ASSERT_TRUE(write_path_log(f.log, path).empty());
    EXPECT_EQ(file_bytes(path).substr(0, 8), "LPELOG2\n");
    Expected<PathLog> back = read_path_log(path);
    ASSERT_TRUE(back.has_value()) << back.errors().front().message;
    expect_same_log(f.log, *back);
    std::filesystem::remove(path);
}

TEST(PathLogFileTest, FilesAreTheSameBytesForAnyWriterThreadCount) {
    // The bands are compressed in parallel; each is its own stream, so the file may not depend
    // on how many threads wrote it.
    RenderSettings s = testing::small_room_settings();
    s.height = 3 * 16 + 5;  // four bands, the last one short
    const RenderedFrame f = render_logged(s);
    auto bytes_written = [&](int threads) {
        const std::string path = temporary_path("threads_" + std::to_string(threads) + ".lpl");
        EXPECT_TRUE(write_path_log(f.log, path, threads).empty());
        const std::string bytes = file_bytes(path);
        std::filesystem::remove(path);
        return bytes;
    };
    const std::string one = bytes_written(1);
    ASSERT_FALSE(one.empty());
    for (int threads : {2, 3, 8, 0}) {
        EXPECT_EQ(bytes_written(threads), one) << threads << " threads";
    }
}

TEST(PathLogFileTest, LogsReadAreTheSameForAnyReaderThreadCount) {
    RenderSettings s = testing::small_room_settings();
    s.height = 3 * 16 + 5;
    const RenderedFrame f = render_logged(s);
    const std::string path = temporary_path("read_threads.lpl");
    ASSERT_TRUE(write_path_log(f.log, path).empty());
    for (int threads : {1, 2, 3, 0}) {
        Expected<PathLog> back = read_path_log(path, threads);
        ASSERT_TRUE(back.has_value()) << back.errors().front().message;
        expect_same_log(f.log, *back);
    }
    std::filesystem::remove(path);
}

// What a progress watcher hears while a log is read: counts within the total, the largest one
// growing with the work, and the total last, once the log has been read and checked. The same
// log reads whether or not anyone watches.
TEST(PathLogFileTest, ReadingReportsItsProgressAndEndsAtTheTotal) {
    RenderSettings s = testing::small_room_settings();
    s.height = 3 * 16 + 5;
    const RenderedFrame f = render_logged(s);
    const std::string path = temporary_path("progress.lpl");
    ASSERT_TRUE(write_path_log(f.log, path).empty());
    const std::uint64_t size = file_bytes(path).size();
    for (int threads : {1, 2}) {
        testing::ProgressRecord record;
        Expected<PathLog> back = read_path_log(path, threads, record.watcher());
        ASSERT_TRUE(back.has_value()) << back.errors().front().message;
        expect_same_log(f.log, *back);
        // The file read once, then its four bands inflated and decoded: more than six calls.
        ASSERT_GE(record.calls.size(), 6u) << threads << " threads";
        for (const auto& [done, total] : record.calls) {
            EXPECT_EQ(total, 3 * size);
            EXPECT_LE(done, total);
        }
        EXPECT_EQ(record.calls.back().first, 3 * size);
        EXPECT_LT(record.calls.front().first, 3 * size);
    }
    // A damaged log never reports itself complete.
    std::string bytes = file_bytes(path);
    bytes.resize(bytes.size() - 5);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    testing::ProgressRecord record;
    EXPECT_FALSE(read_path_log(path, 1, record.watcher()).has_value());
    for (const auto& [done, total] : record.calls) {
        EXPECT_LT(done, total);
    }
    std::filesystem::remove(path);
}

TEST(PathLogFileTest, PixelsOutOfKeyOrderAreWrittenSortedWithRepeatsSummed) {
    // A log built by hand need not keep a pixel's keys in order; the file always does.
    const RenderedFrame f = render_logged(testing::small_room_settings());
    PathLog log;
    log.info = f.log.info;
    log.info.x0 = 0, log.info.y0 = 0, log.info.x1 = 2, log.info.y1 = 1;
    log.keys.assign(f.log.keys.begin(), f.log.keys.begin() + 3);
    log.offsets = {0, 3, 3};
    log.entry_keys = {2, 0, 2};
    log.entry_values = {{1, 2, 3}, {4, 5, 6}, {0.5f, 0.5f, 0.5f}};
    log.alpha = {1, 0};
    const std::string path = temporary_path("out_of_order.lpl");
    ASSERT_TRUE(write_path_log(log, path).empty());
    Expected<PathLog> back = read_path_log(path);
    ASSERT_TRUE(back.has_value()) << back.errors().front().message;
    EXPECT_EQ(back->offsets, (std::vector<std::uint64_t>{0, 2, 2}));
    EXPECT_EQ(back->entry_keys, (std::vector<std::uint32_t>{0, 2}));
    ASSERT_EQ(back->entry_values.size(), 2u);
    EXPECT_EQ(back->entry_values[0].g, 5.0f);
    EXPECT_EQ(back->entry_values[1].r, 1.5f);
    EXPECT_EQ(back->entry_values[1].b, 3.5f);
    std::filesystem::remove(path);
}

TEST(PathLogFileTest, VersionOneLogsStillRead) {
    Expected<PathLog> v1 = read_path_log(kVersionOneLog);
    ASSERT_TRUE(v1.has_value()) << v1.errors().front().message;
    EXPECT_EQ(v1->info.window_pixels(), 240u);
    EXPECT_EQ(v1->keys.size(), 228u);
    EXPECT_EQ(v1->entry_keys.size(), 1590u);
    EXPECT_EQ(v1->info.kinds.size(), 18u);
    expect_keys_increase_in_every_pixel(*v1);
    // The totals lpl.py reads from the file (sums in double precision).
    double r = 0, g = 0, b = 0, alpha = 0;
    for (const LogValue& v : v1->entry_values) {
        r += v.r, g += v.g, b += v.b;
    }
    for (float a : v1->alpha) {
        alpha += a;
    }
    EXPECT_NEAR(r, 446.4981387709927, 1e-9 * 446.5);
    EXPECT_NEAR(g, 398.03902043171263, 1e-9 * 398.0);
    EXPECT_NEAR(b, 367.00670534356914, 1e-9 * 367.0);
    EXPECT_EQ(alpha, 960.0);
    // Written again, it is a version-2 file with the same contents.
    const std::string path = temporary_path("from_v1.lpl");
    ASSERT_TRUE(write_path_log(*v1, path).empty());
    Expected<PathLog> v2 = read_path_log(path);
    ASSERT_TRUE(v2.has_value()) << v2.errors().front().message;
    expect_same_log(*v1, *v2);
    std::filesystem::remove(path);
}

// Every truncation and every flipped bit of `bytes` must be an error naming the file.
void expect_damage_refused(const std::string& bytes, const std::string& path, unsigned seed) {
    auto read_bytes = [&](const std::string& data) {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out.write(data.data(), std::streamsize(data.size()));
        out.close();
        return read_path_log(path);
    };
    std::mt19937 rng(seed);
    for (int i = 0; i < 200; ++i) {
        const std::size_t length = rng() % bytes.size();
        Expected<PathLog> log = read_bytes(bytes.substr(0, length));
        EXPECT_FALSE(log.has_value()) << "truncated to " << length << " bytes";
    }
    // Checksums, lengths and structure are all checked; the signature's 8 bytes too.
    for (int i = 0; i < 308; ++i) {
        std::string copy = bytes;
        const std::size_t at = i < 8 ? std::size_t(i) : rng() % copy.size();
        copy[at] = char(copy[at] ^ (1 << (rng() % 8)));
        Expected<PathLog> log = read_bytes(copy);
        EXPECT_FALSE(log.has_value()) << "bit flipped at byte " << at;
        if (!log.has_value()) {
            EXPECT_NE(log.errors().front().message.find(path), std::string::npos);
        }
    }
    EXPECT_TRUE(read_bytes(bytes).has_value()) << "the undamaged file";
    std::filesystem::remove(path);
}

TEST(PathLogFileTest, DamagedFilesAreRefusedNeverMisread) {
    RenderSettings s = testing::small_room_settings();
    s.width = 16;
    s.height = 20;  // two bands
    s.sample_end = 4;
    const RenderedFrame f = render_logged(s);
    const std::string path = temporary_path("damaged.lpl");
    ASSERT_TRUE(write_path_log(f.log, path).empty());
    expect_damage_refused(file_bytes(path), path, 11);
}

TEST(PathLogFileTest, DamagedVersionOneFilesAreRefusedNeverMisread) {
    const std::string bytes = file_bytes(kVersionOneLog);
    ASSERT_FALSE(bytes.empty());
    expect_damage_refused(bytes, temporary_path("damaged_v1.lpl"), 12);
}

}  // namespace
}  // namespace lpe::render
