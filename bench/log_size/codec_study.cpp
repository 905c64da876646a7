// codec_study: which layout and codec should a path log's pixel bands use? Re-encodes the bands
// of existing logs several ways and compresses each band with each candidate codec.
//
// Layouts (each band's raw payload, as a writer would build it; 16 rows a band):
//   v1              per pixel count and alpha, then per entry key, R, G, B (format v1)
//   planar          each field an array (counts, alphas, keys, R, G, B), split into byte planes
//   planar-sorted   also a pixel's entries sorted by key id, keys stored as gaps (id - prev - 1)
//   planar-sorted-rgb-one-array   the same with R, G and B one array of 3E words (in byte
//                   planes: byte 0 of all R, all G, all B, then byte 1 ...)
//   planar-sorted-xor   planar-sorted with G and B stored as their bits XOR R's bits
//   v2              both: format version 2's layout (docs/pathlog.md 3.7)
// Codecs: zlib (compress2) levels 1 and 6, libdeflate levels 1, 4 and 6 (when built with
// libdeflate-dev installed; optional), zstd levels -1 to 3.
//
// Prints one CSV row per (log, layout, codec): raw and stored bytes of the bands, bytes per
// pixel of the bands, and the CPU seconds to compress and decompress every band on one thread
// (best of --repeat). Every decompressed band is compared with its raw payload. Each codec and
// level is its own function (compress_with<...>, decompress_with<...>), so that one run under
// `valgrind --tool=callgrind` gives each one's instruction count (callgrind_annotate --inclusive).
#include "lpe/path_log.h"

#include <zlib.h>
#include <zstd.h>
#ifdef LPE_HAVE_LIBDEFLATE
#include <libdeflate.h>
#endif

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <functional>
#include <iostream>
#include <numeric>
#include <string>
#include <vector>

namespace {

using lpe::LogValue;
using lpe::PathLog;

constexpr int kBandRows = 16;

double cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// Appends the `width`-byte little-endian words of `words` plane by plane: byte 0 of every word,
// then byte 1, ... (OpenEXR's ZIP predictor does the same split).
template <typename T>
void append_planes(std::string& out, const std::vector<T>& words) {
    static_assert(sizeof(T) == 4);
    const std::size_t n = words.size();
    const std::size_t at = out.size();
    out.resize(at + 4 * n);
    for (std::size_t i = 0; i < n; ++i) {
        std::uint32_t v = 0;
        std::memcpy(&v, &words[i], 4);
        for (std::size_t b = 0; b < 4; ++b) {
            out[at + b * n + i] = char((v >> (8 * b)) & 0xFF);
        }
    }
}

struct BandFields {
    std::vector<std::uint32_t> counts, keys;
    std::vector<float> alpha, r, g, b;
};

BandFields band_fields(const PathLog& log, std::size_t first, std::size_t last, bool sorted) {
    BandFields f;
    std::vector<std::pair<std::uint32_t, LogValue>> pixel;
    for (std::size_t p = first; p < last; ++p) {
        pixel.clear();
        for (std::uint64_t e = log.offsets[p]; e < log.offsets[p + 1]; ++e) {
            pixel.emplace_back(log.entry_keys[e], log.entry_values[e]);
        }
        if (sorted) {
            std::sort(pixel.begin(), pixel.end(),
                      [](const auto& a, const auto& b) { return a.first < b.first; });
        }
        f.counts.push_back(std::uint32_t(pixel.size()));
        f.alpha.push_back(log.alpha[p]);
        std::uint32_t previous = ~std::uint32_t(0);
        for (const auto& [key, value] : pixel) {
            f.keys.push_back(sorted ? key - previous - 1 : key);
            previous = key;
            f.r.push_back(value.r), f.g.push_back(value.g), f.b.push_back(value.b);
        }
    }
    return f;
}

std::string layout_v1(const PathLog& log, std::size_t first, std::size_t last) {
    std::string out;
    auto put = [&out](const void* v) { out.append(static_cast<const char*>(v), 4); };
    for (std::size_t p = first; p < last; ++p) {
        const std::uint32_t count = std::uint32_t(log.offsets[p + 1] - log.offsets[p]);
        put(&count), put(&log.alpha[p]);
        for (std::uint64_t e = log.offsets[p]; e < log.offsets[p + 1]; ++e) {
            put(&log.entry_keys[e]);
            put(&log.entry_values[e].r), put(&log.entry_values[e].g), put(&log.entry_values[e].b);
        }
    }
    return out;
}

// The bits of b XOR those of a: zero where the channels are equal (grey paths under white
// light), and zero high bits where they are close.
float xor_bits(float a, float b) {
    std::uint32_t u = 0, v = 0;
    std::memcpy(&u, &a, 4), std::memcpy(&v, &b, 4);
    v ^= u;
    std::memcpy(&b, &v, 4);
    return b;
}

std::string layout_planar(const PathLog& log,
                          std::size_t first,
                          std::size_t last,
                          bool sorted,
                          bool interleave_rgb,
                          bool xor_rgb = false) {
    BandFields f = band_fields(log, first, last, sorted);
    if (xor_rgb) {
        for (std::size_t i = 0; i < f.r.size(); ++i) {
            f.g[i] = xor_bits(f.r[i], f.g[i]);
            f.b[i] = xor_bits(f.r[i], f.b[i]);
        }
    }
    std::string out;
    append_planes(out, f.counts);
    append_planes(out, f.alpha);
    append_planes(out, f.keys);
    if (!interleave_rgb) {
        append_planes(out, f.r), append_planes(out, f.g), append_planes(out, f.b);
        return out;
    }
    std::string r, g, b;
    append_planes(r, f.r), append_planes(g, f.g), append_planes(b, f.b);
    const std::size_t n = f.r.size();
    for (std::size_t plane = 0; plane < 4; ++plane) {
        out.append(r, plane * n, n), out.append(g, plane * n, n), out.append(b, plane * n, n);
    }
    return out;
}

// The candidate codecs. Each returns the compressed bytes, and decompresses into `out` (sized
// to the raw payload), returning false on any error.
template <int Level>
__attribute__((noinline)) std::string compress_zlib(const std::string& raw) {
    uLongf size = compressBound(uLong(raw.size()));
    std::string out(size, '\0');
    compress2(reinterpret_cast<Bytef*>(out.data()), &size,
              reinterpret_cast<const Bytef*>(raw.data()), uLong(raw.size()), Level);
    out.resize(size);
    return out;
}
__attribute__((noinline)) bool decompress_zlib(const std::string& stored, std::string& out) {
    uLongf size = uLongf(out.size());
    return uncompress(reinterpret_cast<Bytef*>(out.data()), &size,
                      reinterpret_cast<const Bytef*>(stored.data()), uLong(stored.size()))
               == Z_OK
           && size == out.size();
}

template <int Level>
__attribute__((noinline)) std::string compress_zstd(const std::string& raw) {
    static ZSTD_CCtx* context = ZSTD_createCCtx();
    std::string out(ZSTD_compressBound(raw.size()), '\0');
    const std::size_t size =
        ZSTD_compressCCtx(context, out.data(), out.size(), raw.data(), raw.size(), Level);
    out.resize(ZSTD_isError(size) ? 0 : size);
    return out;
}
__attribute__((noinline)) bool decompress_zstd(const std::string& stored, std::string& out) {
    static ZSTD_DCtx* context = ZSTD_createDCtx();
    const std::size_t size =
        ZSTD_decompressDCtx(context, out.data(), out.size(), stored.data(), stored.size());
    return !ZSTD_isError(size) && size == out.size();
}

#ifdef LPE_HAVE_LIBDEFLATE
template <int Level>
__attribute__((noinline)) std::string compress_libdeflate(const std::string& raw) {
    static libdeflate_compressor* compressor = libdeflate_alloc_compressor(Level);
    std::string out(libdeflate_zlib_compress_bound(compressor, raw.size()), '\0');
    out.resize(
        libdeflate_zlib_compress(compressor, raw.data(), raw.size(), out.data(), out.size()));
    return out;
}
__attribute__((noinline)) bool decompress_libdeflate(const std::string& stored, std::string& out) {
    static libdeflate_decompressor* decompressor = libdeflate_alloc_decompressor();
    std::size_t size = 0;
    return libdeflate_zlib_decompress(decompressor, stored.data(), stored.size(), out.data(),
                                      out.size(), &size)
               == LIBDEFLATE_SUCCESS
           && size == out.size();
}
#endif

struct Codec {
    std::string name;
    std::function<std::string(const std::string&)> compress;
    std::function<bool(const std::string&, std::string&)> decompress;
};

std::vector<Codec> codecs() {
    std::vector<Codec> all = {
        {"zlib-1", compress_zlib<1>, decompress_zlib},
        {"zlib-6", compress_zlib<6>, decompress_zlib},
#ifdef LPE_HAVE_LIBDEFLATE
        {"libdeflate-1", compress_libdeflate<1>, decompress_libdeflate},
        {"libdeflate-4", compress_libdeflate<4>, decompress_libdeflate},
        {"libdeflate-6", compress_libdeflate<6>, decompress_libdeflate},
#endif
        {"zstd--1", compress_zstd<-1>, decompress_zstd},
        {"zstd-1", compress_zstd<1>, decompress_zstd},
        {"zstd-2", compress_zstd<2>, decompress_zstd},
        {"zstd-3", compress_zstd<3>, decompress_zstd},
    };
    return all;
}

struct Layout {
    std::string name;
    std::function<std::string(const PathLog&, std::size_t, std::size_t)> build;
};

std::vector<Layout> layouts() {
    return {
        {"v1", layout_v1},
        {"planar", [](const PathLog& l, std::size_t a,
                      std::size_t b) { return layout_planar(l, a, b, false, false); }},
        {"planar-sorted", [](const PathLog& l, std::size_t a,
                             std::size_t b) { return layout_planar(l, a, b, true, false); }},
        {"planar-sorted-rgb-one-array",
         [](const PathLog& l, std::size_t a, std::size_t b) {
             return layout_planar(l, a, b, true, true);
         }},
        {"planar-sorted-xor",
         [](const PathLog& l, std::size_t a, std::size_t b) {
             return layout_planar(l, a, b, true, false, true);
         }},
        {"v2", [](const PathLog& l, std::size_t a,
                  std::size_t b) { return layout_planar(l, a, b, true, true, true); }},
    };
}

}  // namespace

int main(int argc, char** argv) {
    int repeat = 3;
    std::string only_layout, only_codec;
    std::vector<std::string> paths;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--repeat" && i + 1 < argc) {
            repeat = std::max(1, std::atoi(argv[++i]));
        } else if (arg == "--layout" && i + 1 < argc) {
            only_layout = argv[++i];
        } else if (arg == "--codec" && i + 1 < argc) {
            only_codec = argv[++i];
        } else {
            paths.push_back(arg);
        }
    }
    if (paths.empty()) {
        std::cerr << "usage: codec_study [--repeat N] [--layout NAME] [--codec NAME] LOG.lpl...\n";
        return 2;
    }
    std::cout << "log,layout,codec,pixels,entries,raw_bytes,stored_bytes,band_bytes_per_pixel,"
                 "compress_cpu_s,decompress_cpu_s\n";
    for (const std::string& path : paths) {
        lpe::Expected<PathLog> log = lpe::read_path_log(path);
        if (!log) {
            std::cerr << log.errors().front().message << "\n";
            return 1;
        }
        const std::size_t width = std::size_t(log->info.window_width());
        const std::size_t pixels = log->info.window_pixels();
        for (const Layout& layout : layouts()) {
            if (!only_layout.empty() && layout.name != only_layout) {
                continue;
            }
            std::vector<std::string> bands;
            for (std::size_t p = 0; p < pixels; p += kBandRows * width) {
                bands.push_back(layout.build(*log, p, std::min(pixels, p + kBandRows * width)));
            }
            std::size_t raw = 0;
            for (const std::string& b : bands) {
                raw += b.size();
            }
            for (const Codec& codec : codecs()) {
                if (!only_codec.empty() && codec.name != only_codec) {
                    continue;
                }
                double best_compress = 1e30, best_decompress = 1e30;
                std::size_t stored = 0;
                for (int r = 0; r < repeat; ++r) {
                    std::vector<std::string> packed;
                    const double t0 = cpu_seconds();
                    for (const std::string& b : bands) {
                        packed.push_back(codec.compress(b));
                    }
                    const double t1 = cpu_seconds();
                    std::vector<std::string> unpacked;
                    for (const std::string& b : bands) {
                        unpacked.emplace_back(b.size(), '\0');
                    }
                    const double t2 = cpu_seconds();
                    bool ok = true;
                    for (std::size_t i = 0; i < bands.size(); ++i) {
                        ok = codec.decompress(packed[i], unpacked[i]) && ok;
                    }
                    const double t3 = cpu_seconds();
                    if (!ok || unpacked != bands) {
                        std::cerr << path << ": " << codec.name << " does not round-trip\n";
                        return 1;
                    }
                    stored = 0;
                    for (const std::string& p : packed) {
                        stored += p.size();
                    }
                    best_compress = std::min(best_compress, t1 - t0);
                    best_decompress = std::min(best_decompress, t3 - t2);
                }
                std::printf("%s,%s,%s,%zu,%zu,%zu,%zu,%.1f,%.4f,%.4f\n", path.c_str(),
                            layout.name.c_str(), codec.name.c_str(), pixels, log->entry_keys.size(),
                            raw, stored, double(stored) / double(pixels), best_compress,
                            best_decompress);
            }
        }
    }
    return 0;
}
