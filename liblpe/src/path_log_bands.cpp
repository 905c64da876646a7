// Band payloads. Version 2 stores each field of a band as an array split into byte planes (all
// first bytes, then all second bytes, ...), a pixel's keys sorted and stored as gaps, and G and B
// as their bits XOR R's: the counts, keys, the exponent bytes of the values and the channels of
// grey paths become long runs of small numbers or zeros that the codec packs well, while the
// mantissa noise stays in planes of its own. A reduced-precision log (lpe/log_precision.h) has
// its values rounded here, so that no log can claim a precision its bytes do not have.
#include "path_log_bands.h"

#include "path_log_sections.h"

#include "lpe/log_precision.h"

#include <algorithm>
#include <cmath>

namespace lpe::log_io {

namespace {

// Byte b of word i of an n-word field goes to planes[b * n + i].
inline void scatter_word(char* planes, std::size_t n, std::size_t i, std::uint32_t v) {
    planes[i] = char(v & 0xFF);
    planes[n + i] = char((v >> 8) & 0xFF);
    planes[2 * n + i] = char((v >> 16) & 0xFF);
    planes[3 * n + i] = char((v >> 24) & 0xFF);
}
inline std::uint32_t gather_word(const unsigned char* planes, std::size_t n, std::size_t i) {
    return std::uint32_t(planes[i]) | (std::uint32_t(planes[n + i]) << 8)
           | (std::uint32_t(planes[2 * n + i]) << 16) | (std::uint32_t(planes[3 * n + i]) << 24);
}
inline std::uint32_t bits_of(float f) {
    std::uint32_t v = 0;
    std::memcpy(&v, &f, 4);
    return v;
}
inline float float_of(std::uint32_t v) {
    float f = 0;
    std::memcpy(&f, &v, 4);
    return f;
}

// The entries of a band's pixels: offsets[p]..offsets[p + 1] index keys and values.
struct BandEntries {
    std::size_t pixels = 0;
    const std::uint64_t* offsets = nullptr;  ///< pixels + 1
    const float* alpha = nullptr;
    const std::uint32_t* keys = nullptr;
    const LogValue* values = nullptr;
    int mantissa_bits = kFullMantissaBits;  ///< the values are written rounded to this
};

void encode_planes(int y, int y_end, const BandEntries& band, std::string& out) {
    const std::size_t n_pixels = band.pixels;
    const std::uint64_t first = band.offsets[0];
    const std::size_t n = std::size_t(band.offsets[n_pixels] - first);
    out.resize(kBandHeaderV2 + 8 * n_pixels + 16 * n);  // every byte is written below
    char* at = store_u32(out.data(), std::uint32_t(y));
    at = store_u32(at, std::uint32_t(y_end));
    at = store_u32(at, std::uint32_t(n & 0xFFFFFFFFu));
    at = store_u32(at, std::uint32_t(std::uint64_t(n) >> 32));
    char* counts = at;
    char* alpha = counts + 4 * n_pixels;
    char* gaps = alpha + 4 * n_pixels;
    char* rgb = gaps + 4 * n;  // 3n words: R, then G ^ R, then B ^ R
    const int bits = band.mantissa_bits;
    const bool rounded = bits < kFullMantissaBits;
    for (std::size_t p = 0; p < n_pixels; ++p) {
        scatter_word(counts, n_pixels, p, std::uint32_t(band.offsets[p + 1] - band.offsets[p]));
        scatter_word(alpha, n_pixels, p, bits_of(band.alpha[p]));
        // The first key of a pixel is stored as itself, each next one as the gap to the
        // previous minus one (keys increase strictly, so a gap is never negative).
        std::uint32_t next = 0;
        for (std::uint64_t e = band.offsets[p]; e < band.offsets[p + 1]; ++e) {
            const std::size_t i = std::size_t(e - first);
            scatter_word(gaps, n, i, band.keys[e] - next);
            next = band.keys[e] + 1;
            LogValue v = band.values[e];
            if (rounded) {
                v = {round_to_mantissa_bits(v.r, bits), round_to_mantissa_bits(v.g, bits),
                     round_to_mantissa_bits(v.b, bits)};
            }
            const std::uint32_t r = bits_of(v.r);
            scatter_word(rgb, 3 * n, i, r);
            scatter_word(rgb, 3 * n, n + i, bits_of(v.g) ^ r);
            scatter_word(rgb, 3 * n, 2 * n + i, bits_of(v.b) ^ r);
        }
    }
}

}  // namespace

void canonicalize_pixel(std::vector<std::pair<std::uint32_t, LogValue>>& entries) {
    // Stable, so that repeats are summed in the order they came.
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::size_t kept = 0;
    for (std::size_t i = 0; i < entries.size(); ++i) {
        if (kept > 0 && entries[kept - 1].first == entries[i].first) {
            LogValue& sum = entries[kept - 1].second;
            sum.r += entries[i].second.r, sum.g += entries[i].second.g;
            sum.b += entries[i].second.b;
        } else {
            entries[kept++] = entries[i];
        }
    }
    entries.resize(kept);
}

void encode_band_v2(const PathLog& log, int y, int y_end, std::string& out) {
    const std::size_t width = std::size_t(log.info.window_width());
    const std::size_t first = std::size_t(y - log.info.y0) * width;
    const std::size_t last = std::size_t(y_end - log.info.y0) * width;
    bool in_order = true;
    for (std::size_t p = first; p < last && in_order; ++p) {
        for (std::uint64_t e = log.offsets[p]; e + 1 < log.offsets[p + 1] && in_order; ++e) {
            in_order = log.entry_keys[e] < log.entry_keys[e + 1];
        }
    }
    if (in_order) {
        encode_planes(y, y_end,
                      {last - first, &log.offsets[first], &log.alpha[first], log.entry_keys.data(),
                       log.entry_values.data(), log.info.mantissa_bits},
                      out);
        return;
    }
    // A log not in the in-memory order: a canonical copy of the band.
    std::vector<std::uint64_t> offsets{0};
    std::vector<std::uint32_t> keys;
    std::vector<LogValue> values;
    std::vector<std::pair<std::uint32_t, LogValue>> pixel;
    for (std::size_t p = first; p < last; ++p) {
        pixel.clear();
        for (std::uint64_t e = log.offsets[p]; e < log.offsets[p + 1]; ++e) {
            pixel.emplace_back(log.entry_keys[e], log.entry_values[e]);
        }
        canonicalize_pixel(pixel);
        for (const auto& [key, value] : pixel) {
            keys.push_back(key), values.push_back(value);
        }
        offsets.push_back(keys.size());
    }
    encode_planes(y, y_end,
                  {last - first, offsets.data(), &log.alpha[first], keys.data(), values.data(),
                   log.info.mantissa_bits},
                  out);
}

bool read_band_shape_v2(std::string_view raw, std::size_t width, BandShape& shape) {
    Reader header(raw);
    std::uint32_t y0 = 0, y1 = 0;
    std::uint64_t entries = 0;
    if (!header.u32(y0) || !header.u32(y1) || !header.u64(entries) || y1 <= y0 || y1 - y0 > 65536) {
        return false;
    }
    shape.y0 = int(y0), shape.y1 = int(y1), shape.entries = entries;
    shape.pixels = std::size_t(y1 - y0) * width;
    const std::uint64_t fixed = kBandHeaderV2 + 8 * std::uint64_t(shape.pixels);
    return raw.size() >= fixed && (raw.size() - fixed) % 16 == 0
           && (raw.size() - fixed) / 16 == entries;
}

bool decode_band_v2(std::string_view raw,
                    const BandShape& shape,
                    std::uint32_t key_count,
                    const BandSlices& out,
                    std::string& why) {
    const std::size_t n_pixels = shape.pixels;
    const std::size_t n = std::size_t(shape.entries);
    const auto* counts = reinterpret_cast<const unsigned char*>(raw.data()) + kBandHeaderV2;
    const unsigned char* alpha = counts + 4 * n_pixels;
    const unsigned char* gaps = alpha + 4 * n_pixels;
    const unsigned char* rgb = gaps + 4 * n;
    std::size_t i = 0;
    for (std::size_t p = 0; p < n_pixels; ++p) {
        const float a = float_of(gather_word(alpha, n_pixels, p));
        const std::uint32_t count = gather_word(counts, n_pixels, p);
        if (!std::isfinite(a) || count > n - i) {
            why = !std::isfinite(a) ? "a coverage that is not finite"
                                    : "pixel entry counts that exceed the band's entries";
            return false;
        }
        out.alpha[p] = a;
        out.offsets[p] = out.first_entry + i;
        std::uint64_t next = 0;  // the smallest key the next entry may have
        for (const std::size_t end = i + count; i < end; ++i) {
            const std::uint64_t key = next + gather_word(gaps, n, i);
            const std::uint32_t r = gather_word(rgb, 3 * n, i);
            const LogValue v{float_of(r), float_of(gather_word(rgb, 3 * n, n + i) ^ r),
                             float_of(gather_word(rgb, 3 * n, 2 * n + i) ^ r)};
            if (key >= key_count || !std::isfinite(v.r) || !std::isfinite(v.g)
                || !std::isfinite(v.b)) {
                why = "an unknown key or a value that is not finite";
                return false;
            }
            out.keys[i] = std::uint32_t(key);
            out.values[i] = v;
            next = key + 1;
        }
    }
    if (i != n) {
        why = "pixel entry counts that do not add up to the band's entries";
        return false;
    }
    return true;
}

bool decode_band_v1(std::string_view raw,
                    std::size_t width,
                    int y1_window,
                    std::uint32_t key_count,
                    DecodedBandV1& band,
                    std::string& why) {
    Reader in(raw);
    std::uint32_t y0 = 0, y1 = 0;
    if (!in.u32(y0) || !in.u32(y1) || y1 <= y0 || int(y1) > y1_window) {
        why = "rows that do not fit the window";
        return false;
    }
    band.y0 = int(y0), band.y1 = int(y1);
    const std::size_t pixels = std::size_t(y1 - y0) * width;
    std::vector<std::pair<std::uint32_t, LogValue>> pixel;
    for (std::size_t p = 0; p < pixels; ++p) {
        std::uint32_t count = 0;
        float alpha = 0;
        if (!in.u32(count) || !in.f32(alpha) || !std::isfinite(alpha)) {
            why = "too few bytes for its pixels";
            return false;
        }
        band.alpha.push_back(alpha);
        pixel.clear();
        for (std::uint32_t e = 0; e < count; ++e) {
            std::uint32_t key = 0;
            LogValue v;
            if (!in.u32(key) || !in.f32(v.r) || !in.f32(v.g) || !in.f32(v.b)) {
                why = "too few bytes for its pixels";
                return false;
            }
            if (key >= key_count || !std::isfinite(v.r) || !std::isfinite(v.g)
                || !std::isfinite(v.b)) {
                why = "an unknown key or a value that is not finite";
                return false;
            }
            pixel.emplace_back(key, v);
        }
        band.file_entries += count;
        canonicalize_pixel(pixel);
        band.counts.push_back(std::uint32_t(pixel.size()));
        for (const auto& [key, v] : pixel) {
            band.keys.push_back(key), band.values.push_back(v);
        }
    }
    if (!in.done()) {
        why = "trailing bytes";
        return false;
    }
    return true;
}

}  // namespace lpe::log_io
