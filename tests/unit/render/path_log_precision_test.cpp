// Reduced-precision path logs (lpe-render --log-mantissa-bits; docs/pathlog.md 3.4, 6): a log at
// full precision is the bytes it always was, a reduced one holds every sum rounded to the
// precision its header states, certified AOVs from it are within the stated bound of the
// render-time AOVs, merges take the coarsest precision, and a malformed precision is refused.
#include "test_scenes.h"

#include "lpe/log_precision.h"
#include "lpe/path_log.h"
#include "render/renderer.h"

#include <gtest/gtest.h>
#include <zlib.h>
#include <zstd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <utility>

namespace lpe::render {
namespace {

// A version-2 log written by lpe-render before the precision option existed (commit e4cce72):
//   lpe-render examples/cornell/cornell.gltf -o x.exr --res 64x64 --crop 26,14,38,34 --spp 4
//       --threads 1 -q --log cornell_12x20_v2.lpl
const std::string kFullPrecisionLog =
    std::string(LPE_SOURCE_DIR) + "/tests/unit/render/data/cornell_12x20_v2.lpl";

std::string temporary_path(const std::string& name) {
    return (std::filesystem::temp_directory_path() / ("lpe_path_log_precision_test_" + name))
        .string();
}

std::string file_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void write_bytes(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
}

// Writes `log` at `bits` and reads it back; the file's size in `bytes`.
PathLog written_at(PathLog log, int bits, const std::string& name, std::size_t* bytes = nullptr) {
    log.info.mantissa_bits = bits;
    const std::string path = temporary_path(name);
    EXPECT_TRUE(write_path_log(log, path).empty());
    if (bytes) {
        *bytes = std::filesystem::file_size(path);
    }
    Expected<PathLog> back = read_path_log(path);
    std::filesystem::remove(path);
    EXPECT_TRUE(back.has_value()) << back.errors().front().message;
    return back ? std::move(back).value() : PathLog{};
}

RenderedFrame render_logged(RenderSettings s, const std::vector<AovRequest>& aovs = {}) {
    s.log_prefix_length = 4;
    return testing::render_room(s, aovs);
}

TEST(PathLogPrecisionTest, FullPrecisionLogsAreTheBytesTheyWere) {
    Expected<PathLog> log = read_path_log(kFullPrecisionLog);
    ASSERT_TRUE(log.has_value()) << log.errors().front().message;
    EXPECT_EQ(log->info.mantissa_bits, kFullMantissaBits);
    const std::string path = temporary_path("full.lpl");
    ASSERT_TRUE(write_path_log(*log, path).empty());
    EXPECT_TRUE(file_bytes(path) == file_bytes(kFullPrecisionLog))
        << "a full-precision log written again is not the file written before the option existed";
    std::filesystem::remove(path);
}

TEST(PathLogPrecisionTest, ReducedLogsHoldEverySumRoundedToTheirPrecision) {
    const RenderedFrame f = render_logged(testing::small_room_settings());
    std::size_t full_bytes = 0;
    written_at(f.log, kFullMantissaBits, "full_size.lpl", &full_bytes);
    std::size_t previous_bytes = full_bytes;
    for (int bits : {16, 10, 1}) {
        std::size_t bytes = 0;
        const PathLog back = written_at(f.log, bits, "reduced.lpl", &bytes);
        EXPECT_EQ(back.info.mantissa_bits, bits);
        EXPECT_TRUE(back.keys == f.log.keys);
        EXPECT_EQ(back.offsets, f.log.offsets);
        EXPECT_EQ(back.entry_keys, f.log.entry_keys);
        EXPECT_EQ(back.alpha, f.log.alpha) << "coverage is not rounded";
        ASSERT_EQ(back.entry_values.size(), f.log.entry_values.size());
        const double bound = mantissa_rounding_bound(bits);
        std::size_t changed = 0;
        for (std::size_t e = 0; e < back.entry_values.size(); ++e) {
            const LogValue &a = f.log.entry_values[e], &b = back.entry_values[e];
            const std::pair<float, float> channels[3] = {{a.r, b.r}, {a.g, b.g}, {a.b, b.b}};
            for (const auto& [x, y] : channels) {
                ASSERT_EQ(y, round_to_mantissa_bits(x, bits)) << "entry " << e;
                ASSERT_LE(std::abs(double(y) - double(x)), bound * std::abs(double(x)));
                changed += y != x;
            }
        }
        EXPECT_GT(changed, back.entry_values.size()) << "at " << bits << " bits";
        EXPECT_LT(bytes, previous_bytes) << "at " << bits << " bits";
        previous_bytes = bytes;
        // Rounding again changes nothing: a reduced log rewritten is the same log.
        const PathLog again = written_at(back, bits, "again.lpl");
        for (std::size_t e = 0; e < back.entry_values.size(); ++e) {
            ASSERT_EQ(again.entry_values[e].r, back.entry_values[e].r);
            ASSERT_EQ(again.entry_values[e].b, back.entry_values[e].b);
        }
    }
}

void expect_within(const std::vector<Rgb>& render_time,
                   const std::vector<LogValue>& from_log,
                   const PathLogInfo& info,
                   double bound,
                   const std::string& what) {
    double worst = 0;
    for (int y = info.y0; y < info.y1; ++y) {
        for (int x = info.x0; x < info.x1; ++x) {
            const Rgb& a = render_time[std::size_t(y * info.width + x)];
            const LogValue& b =
                from_log[std::size_t((y - info.y0) * info.window_width() + (x - info.x0))];
            const std::pair<float, float> channels[3] = {{a.r, b.r}, {a.g, b.g}, {a.b, b.b}};
            for (const auto& [u, v] : channels) {
                // The rounding's bound on the pixel, and float summation (the tolerance of the
                // full-precision test, path_log_test.cpp).
                const double allowed = bound * std::abs(double(u)) + 1e-5 * std::max(1.0f, u);
                EXPECT_LE(std::abs(double(u) - double(v)), allowed)
                    << what << " at (" << x << ", " << y << ")";
                worst = std::max(worst, std::abs(double(u) - double(v)));
            }
        }
    }
    EXPECT_GT(worst, 0.0) << what << ": the rounding should show";
}

TEST(PathLogPrecisionTest, CertifiedAovsAreWithinTheStatedBoundOfTheRenderTimeAovs) {
    const std::vector<std::string> expressions = {"C.*", "C<RD>L", "C<RD>.+L", "C<R[GS]>.*",
                                                  "C.'cube'.*"};
    std::vector<AovRequest> requests;
    for (const std::string& e : expressions) {
        requests.push_back({e, CompiledExpression::compile(e).value()});
    }
    const RenderedFrame f = render_logged(testing::small_room_settings(), requests);
    for (int bits : {16, 10}) {
        const PathLog log = written_at(f.log, bits, "certified.lpl");
        for (std::size_t i = 0; i < expressions.size(); ++i) {
            const LogAov aov =
                evaluate_log(log, CompiledExpression::compile(expressions[i]).value());
            // Certification is about keys: the rounding does not change it.
            EXPECT_TRUE(aov.exact()) << expressions[i];
            expect_within(f.aovs[i], aov.image, log.info, mantissa_rounding_bound(bits),
                          expressions[i] + " at " + std::to_string(bits) + " bits");
        }
        expect_within(f.beauty, log_beauty(log), log.info, mantissa_rounding_bound(bits), "beauty");
    }
}

TEST(PathLogPrecisionTest, LogsOfDifferentPrecisionsMergeAtTheCoarsest) {
    RenderSettings first = testing::small_room_settings(), second = first;
    second.sample_begin = 8;
    second.sample_end = 16;
    PathLog fine = render_logged(first).log, coarse = render_logged(second).log;
    fine.info.mantissa_bits = 16;
    coarse = written_at(coarse, 10, "coarse.lpl");
    Expected<PathLog> merged = merge_path_logs({fine, coarse});
    ASSERT_TRUE(merged.has_value()) << merged.errors().front().message;
    EXPECT_EQ(merged->info.mantissa_bits, 10);
    // Written, every sum of the merge is rounded to the coarsest precision.
    const PathLog back = written_at(*merged, merged->info.mantissa_bits, "merged.lpl");
    EXPECT_EQ(back.info.mantissa_bits, 10);
    ASSERT_EQ(back.entry_values.size(), merged->entry_values.size());
    for (std::size_t e = 0; e < back.entry_values.size(); ++e) {
        ASSERT_EQ(back.entry_values[e].g, round_to_mantissa_bits(merged->entry_values[e].g, 10));
    }
    // Windows of different precisions too.
    RenderSettings left = testing::small_room_settings(), right = left;
    left.crop = {0, 0, 16, 24};
    right.crop = {16, 0, 32, 24};
    PathLog a = render_logged(left).log, b = render_logged(right).log;
    b.info.mantissa_bits = 12;
    Expected<PathLog> tiled = merge_path_logs({a, b});
    ASSERT_TRUE(tiled.has_value()) << tiled.errors().front().message;
    EXPECT_EQ(tiled->info.mantissa_bits, 12);
}

TEST(PathLogPrecisionTest, ThePrecisionMustBeOneTheFormatKnows) {
    const PathLog log = render_logged(testing::small_room_settings()).log;
    for (int bits : {0, -3, 24}) {
        PathLog bad = log;
        bad.info.mantissa_bits = bits;
        const std::string path = temporary_path("never.lpl");
        const std::vector<Diagnostic> errors = write_path_log(bad, path);
        ASSERT_FALSE(errors.empty()) << bits;
        EXPECT_NE(errors.front().message.find("mantissa bits"), std::string::npos)
            << errors.front().message;
        EXPECT_FALSE(std::filesystem::exists(path)) << "a file was written at " << bits;
    }
}

// The file `bytes` with its INFO section's text replaced by edit(text), CRCs recomputed:
// a file whose only fault is in what the header says.
std::string with_info(const std::string& bytes,
                      const std::function<std::string(std::string)>& edit) {
    auto u64_at = [&](std::size_t at) {
        std::uint64_t v = 0;
        std::memcpy(&v, bytes.data() + at, 8);  // little-endian, as this machine
        return v;
    };
    const std::size_t start = 8;
    const std::size_t stored = std::size_t(u64_at(start + 8));
    const std::size_t raw_size = std::size_t(u64_at(start + 16));
    std::string text(raw_size, '\0');
    EXPECT_EQ(ZSTD_decompress(text.data(), raw_size, bytes.data() + start + 24, stored), raw_size);
    text = edit(text);
    std::string stream(ZSTD_compressBound(text.size()), '\0');
    stream.resize(ZSTD_compress(stream.data(), stream.size(), text.data(), text.size(), 1));
    std::string section = bytes.substr(start, 8);  // tag and codec
    auto put = [](std::string& out, std::uint64_t v, int n) {
        for (int i = 0; i < n; ++i) {
            out += char((v >> (8 * i)) & 0xFF);
        }
    };
    put(section, stream.size(), 8);
    put(section, text.size(), 8);
    section += stream;
    const auto crc = [](const std::string& s) {
        return std::uint32_t(
            crc32(0, reinterpret_cast<const Bytef*>(s.data()), static_cast<uInt>(s.size())));
    };
    const std::uint32_t stored_crc = crc(section);
    put(section, crc(text), 4);
    put(section, stored_crc, 4);
    return bytes.substr(0, start) + section + bytes.substr(start + 24 + stored + 8);
}

TEST(PathLogPrecisionTest, AMalformedPrecisionInTheHeaderIsRefused) {
    const std::string good = file_bytes(kFullPrecisionLog);
    ASSERT_FALSE(good.empty());
    const std::string path = temporary_path("header.lpl");
    // The untouched header re-encoded reads (the helper is sound), and a stated precision reads.
    write_bytes(path, with_info(good, [](std::string t) { return t; }));
    ASSERT_TRUE(read_path_log(path).has_value());
    write_bytes(path, with_info(good, [](std::string t) { return t + "mantissa_bits=12\n"; }));
    Expected<PathLog> stated = read_path_log(path);
    ASSERT_TRUE(stated.has_value()) << stated.errors().front().message;
    EXPECT_EQ(stated->info.mantissa_bits, 12);
    write_bytes(path, with_info(good, [](std::string t) { return t + "mantissa_bits=23\n"; }));
    ASSERT_TRUE(read_path_log(path).has_value()) << "23, float32's own, is full precision";
    for (const char* value : {"0", "24", "-1", "12x", ""}) {
        write_bytes(path, with_info(good, [&](std::string t) {
                        return t + "mantissa_bits=" + value + "\n";
                    }));
        Expected<PathLog> log = read_path_log(path);
        ASSERT_FALSE(log.has_value()) << "mantissa_bits=" << value;
        EXPECT_NE(log.errors().front().message.find("mantissa_bits"), std::string::npos)
            << log.errors().front().message;
    }
    std::filesystem::remove(path);
}

}  // namespace
}  // namespace lpe::render
