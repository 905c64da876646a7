// Building path logs from render tiles (path_key_cache.cpp fills them), and merging logs
// (path_log_eval.cpp evaluates them).
#include "lpe/path_log.h"

#include "parallel_ranges.h"
#include "path_log_bands.h"

#include "lpe/check.h"
#include "lpe/path_notation.h"

#include <algorithm>
#include <map>
#include <string_view>
#include <unordered_map>

namespace lpe {

namespace {

// Copies pixel `local` of `tile` to window pixel p of the log, its cache's ids mapped to the log's
// by `to_log`, in increasing log id. The tile's pixel is in increasing cache id, so it is in log
// order already wherever its cache's ids are in the log's order (always, when one cache filled
// the tiles in order); only the others are sorted, in `scratch`.
void copy_pixel(const PathLogTile& tile,
                std::size_t local,
                const std::uint32_t* to_log,
                std::size_t p,
                PathLog& log,
                std::vector<std::pair<std::uint32_t, LogValue>>& scratch) {
    std::uint32_t* keys = log.entry_keys.data() + log.offsets[p];
    LogValue* values = log.entry_values.data() + log.offsets[p];
    const std::size_t begin = tile.pixel_begin[local];
    const std::size_t n = tile.pixel_begin[local + 1] - begin;
    bool in_order = true;
    for (std::size_t i = 0; i < n; ++i) {
        const auto& [key, value] = tile.entries[begin + i];
        keys[i] = to_log[key];
        values[i] = value;
        in_order = in_order && (i == 0 || keys[i - 1] < keys[i]);
    }
    if (in_order) {
        return;
    }
    scratch.clear();
    for (std::size_t i = 0; i < n; ++i) {
        scratch.emplace_back(keys[i], values[i]);
    }
    std::sort(scratch.begin(), scratch.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t i = 0; i < n; ++i) {
        keys[i] = scratch[i].first;
        values[i] = scratch[i].second;
    }
}

}  // namespace

PathLog assemble_log(PathLogInfo info, const std::vector<PathLogTile>& tiles, int nthreads) {
    PathLog log;
    log.info = std::move(info);
    const std::size_t width = std::size_t(log.info.window_width());
    const std::size_t pixels = log.info.window_pixels();
    // Log ids by first appearance: tiles in order, each tile's keys in the order it first saw
    // them. Each cache's ids map to log ids through an array. A key one cache has not mapped yet
    // is new to the log when that cache filled every tile (a one-thread render); otherwise it is
    // hashed (by its bytes, which the caches own), to find it if another cache has it already.
    constexpr std::uint32_t kUnmapped = ~std::uint32_t(0);
    std::vector<const PathKeyCache*> caches;
    std::vector<std::vector<std::uint32_t>> to_log;  // per cache, per cache id
    std::vector<std::size_t> tile_cache(tiles.size(), 0);
    for (std::size_t t = 0; t < tiles.size(); ++t) {
        const PathLogTile& tile = tiles[t];
        if (tile.cache == nullptr) {
            LPE_CHECK(tile.entries.empty());
            continue;
        }
        const auto known = std::find(caches.begin(), caches.end(), tile.cache);
        tile_cache[t] = std::size_t(known - caches.begin());
        if (known == caches.end()) {
            caches.push_back(tile.cache);
            to_log.emplace_back(tile.cache->key_count(), kUnmapped);
        }
    }
    std::unordered_map<std::string_view, std::uint32_t> ids;
    std::vector<std::string_view> encoded;
    for (std::size_t t = 0; t < tiles.size(); ++t) {
        const PathLogTile& tile = tiles[t];
        if (tile.cache == nullptr) {
            continue;
        }
        std::vector<std::uint32_t>& map = to_log[tile_cache[t]];
        for (const std::uint32_t key : tile.keys) {
            if (map[key] != kUnmapped) {
                continue;
            }
            const std::string_view bytes = tile.cache->key_bytes(key);
            if (caches.size() == 1) {
                map[key] = std::uint32_t(encoded.size());
                encoded.push_back(bytes);
                continue;
            }
            auto [it, inserted] = ids.try_emplace(bytes, std::uint32_t(encoded.size()));
            if (inserted) {
                encoded.push_back(bytes);
            }
            map[key] = it->second;
        }
    }
    log.keys.resize(encoded.size());
    for (std::size_t k = 0; k < encoded.size(); ++k) {
        decode_key(encoded[k], log.keys[k]);
    }
    // Where each window pixel is: (tile, pixel in tile); and the log's offsets from the counts.
    std::vector<std::pair<std::size_t, std::size_t>> by_pixel(pixels, {tiles.size(), 0});
    log.alpha.assign(pixels, 0.0f);
    log.offsets.assign(pixels + 1, 0);
    for (std::size_t t = 0; t < tiles.size(); ++t) {
        const PathLogTile& tile = tiles[t];
        for (int y = tile.y0; y < tile.y1; ++y) {
            for (int x = tile.x0; x < tile.x1; ++x) {
                const std::size_t local = std::size_t(y - tile.y0) * std::size_t(tile.x1 - tile.x0)
                                          + std::size_t(x - tile.x0);
                const std::size_t p =
                    std::size_t(y - log.info.y0) * width + std::size_t(x - log.info.x0);
                if (tile.cache != nullptr) {
                    // A tile no cache began (a render stopped before it) has nothing to copy
                    // and no cache whose ids could be mapped.
                    by_pixel[p] = {t, local};
                }
                log.alpha[p] = tile.alpha[local];
                log.offsets[p + 1] = tile.pixel_begin[local + 1] - tile.pixel_begin[local];
            }
        }
    }
    for (std::size_t p = 0; p < pixels; ++p) {
        log.offsets[p + 1] += log.offsets[p];
    }
    log.entry_keys.resize(log.offsets[pixels]);
    log.entry_values.resize(log.offsets[pixels]);
    // Each pixel's entries in increasing log id (a tile holds each key once per pixel), rows in
    // parallel: every pixel has its own slice, so the result does not depend on the threads.
    parallel_ranges(std::size_t(log.info.window_height()), 1, nthreads,
                    [&](std::size_t row_begin, std::size_t row_end) {
                        std::vector<std::pair<std::uint32_t, LogValue>> scratch;
                        for (std::size_t p = row_begin * width; p < row_end * width; ++p) {
                            const auto [t, local] = by_pixel[p];
                            if (t != tiles.size()) {
                                copy_pixel(tiles[t], local, to_log[tile_cache[t]].data(), p, log,
                                           scratch);
                            }
                        }
                    });
    return log;
}

namespace {

// The fields two logs of one shot must share, as (name, value) for a message naming the first
// difference.
std::vector<std::pair<std::string, std::string>> shot_fields(const PathLogInfo& i) {
    std::string kinds;
    for (const Vertex& v : i.kinds.kinds()) {
        kinds += format_vertex(v) + " ";
    }
    return {{"scene", i.scene},
            {"resolution", std::to_string(i.width) + "x" + std::to_string(i.height)},
            {"prefix length K", std::to_string(i.prefix_length)},
            {"max depth", std::to_string(i.max_depth)},
            {"Russian roulette start", std::to_string(i.roulette_start)},
            {"integrator", i.integrator},
            {"sampler", i.sampler},
            {"seed", std::to_string(i.seed)},
            {"vertex kinds", kinds},
            {"camera kind", std::to_string(i.camera)}};
}

Diagnostic merge_error(std::string message, std::vector<std::string> notes = {}) {
    return Diagnostic{
        Severity::Error, ErrorKind::Mismatch, std::move(message), {}, std::move(notes)};
}

}  // namespace

Expected<PathLog> merge_path_logs(const std::vector<PathLog>& logs) {
    if (logs.empty()) {
        return merge_error("nothing to merge");
    }
    const PathLogInfo& first = logs.front().info;
    const auto reference = shot_fields(first);
    for (std::size_t i = 1; i < logs.size(); ++i) {
        const auto fields = shot_fields(logs[i].info);
        for (std::size_t f = 0; f < fields.size(); ++f) {
            if (fields[f].second != reference[f].second) {
                return merge_error("log " + std::to_string(i + 1) + " is of another shot: its "
                                       + fields[f].first + " differs from log 1's",
                                   {"log 1: " + reference[f].second,
                                    "log " + std::to_string(i + 1) + ": " + fields[f].second});
            }
        }
    }
    const bool same_window = std::all_of(logs.begin(), logs.end(), [&](const PathLog& l) {
        return l.info.x0 == first.x0 && l.info.y0 == first.y0 && l.info.x1 == first.x1
               && l.info.y1 == first.y1;
    });
    const bool same_samples = std::all_of(logs.begin(), logs.end(), [&](const PathLog& l) {
        return l.info.sample_begin == first.sample_begin && l.info.sample_end == first.sample_end;
    });
    PathLogInfo info = first;
    // Different precisions merge at the coarsest: the finer logs' values are rounded to it when
    // the result is written, and the result claims no more than its least precise part has.
    for (const PathLog& l : logs) {
        info.mantissa_bits = std::min(info.mantissa_bits, l.info.mantissa_bits);
    }
    if (same_window && logs.size() > 1) {
        // Sample ranges: disjoint, and together one contiguous range.
        std::vector<std::pair<int, int>> ranges;
        for (const PathLog& l : logs) {
            ranges.emplace_back(l.info.sample_begin, l.info.sample_end);
        }
        std::sort(ranges.begin(), ranges.end());
        for (std::size_t i = 1; i < ranges.size(); ++i) {
            if (ranges[i].first != ranges[i - 1].second) {
                return merge_error(
                    "the sample ranges " + std::to_string(ranges[i - 1].first) + ":"
                    + std::to_string(ranges[i - 1].second) + " and "
                    + std::to_string(ranges[i].first) + ":" + std::to_string(ranges[i].second)
                    + (ranges[i].first < ranges[i - 1].second ? " overlap" : " leave a gap"));
            }
        }
        info.sample_begin = ranges.front().first;
        info.sample_end = ranges.back().second;
    } else if (same_samples) {
        // Windows: disjoint, and together one rectangle.
        info.x0 = first.x0, info.y0 = first.y0, info.x1 = first.x1, info.y1 = first.y1;
        std::size_t area = 0;
        for (const PathLog& l : logs) {
            info.x0 = std::min(info.x0, l.info.x0), info.y0 = std::min(info.y0, l.info.y0);
            info.x1 = std::max(info.x1, l.info.x1), info.y1 = std::max(info.y1, l.info.y1);
            area += l.info.window_pixels();
        }
        for (std::size_t i = 0; i < logs.size(); ++i) {
            for (std::size_t j = i + 1; j < logs.size(); ++j) {
                const PathLogInfo &a = logs[i].info, &b = logs[j].info;
                if (a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1) {
                    return merge_error("the windows of logs " + std::to_string(i + 1) + " and "
                                       + std::to_string(j + 1) + " overlap");
                }
            }
        }
        if (area != info.window_pixels()) {
            return merge_error("the windows do not tile a rectangle: they cover "
                               + std::to_string(area) + " of the "
                               + std::to_string(info.window_pixels()) + " pixels around them");
        }
    } else {
        return merge_error("the logs differ in both sample range and window",
                           {"merge sample ranges of one window, or windows of one sample range, "
                            "one step at a time"});
    }

    // Gather the entries of each pixel of the merged window, keys renumbered in first-seen order,
    // then sort each pixel by key and sum repeated keys.
    std::map<std::string, std::uint32_t> ids;
    std::vector<std::string> encoded;
    const std::size_t width = std::size_t(info.window_width());
    std::vector<std::vector<std::pair<std::uint32_t, LogValue>>> pixels(info.window_pixels());
    std::vector<float> alpha(info.window_pixels(), 0.0f);
    for (const PathLog& l : logs) {
        std::vector<std::uint32_t> remap;
        for (const PathKey& key : l.keys) {
            const std::string bytes = encode_key(key);
            auto [it, inserted] = ids.try_emplace(bytes, std::uint32_t(encoded.size()));
            if (inserted) {
                encoded.push_back(bytes);
            }
            remap.push_back(it->second);
        }
        const std::size_t lw = std::size_t(l.info.window_width());
        for (std::size_t p = 0; p < l.info.window_pixels(); ++p) {
            const std::size_t x = std::size_t(l.info.x0 - info.x0) + p % lw;
            const std::size_t y = std::size_t(l.info.y0 - info.y0) + p / lw;
            auto& entries = pixels[y * width + x];
            alpha[y * width + x] += l.alpha[p];
            for (std::uint64_t e = l.offsets[p]; e < l.offsets[p + 1]; ++e) {
                entries.emplace_back(remap[l.entry_keys[e]], l.entry_values[e]);
            }
        }
    }
    for (auto& entries : pixels) {
        log_io::canonicalize_pixel(entries);  // sums repeated keys in the order of the logs
    }
    PathLog merged;
    merged.info = std::move(info);
    for (const std::string& bytes : encoded) {
        PathKey key;
        decode_key(bytes, key);
        merged.keys.push_back(std::move(key));
    }
    merged.alpha = std::move(alpha);
    merged.offsets.assign(pixels.size() + 1, 0);
    for (std::size_t p = 0; p < pixels.size(); ++p) {
        merged.offsets[p] = merged.entry_keys.size();
        for (const auto& [id, v] : pixels[p]) {
            merged.entry_keys.push_back(id);
            merged.entry_values.push_back(v);
        }
    }
    merged.offsets[pixels.size()] = merged.entry_keys.size();
    return merged;
}

}  // namespace lpe
