// The payload of a TILE section, a band of pixel rows: the planar version-2 layout (written and
// read) and the interleaved version-1 layout (read only). docs/pathlog.md 3.7. Private to liblpe.
#pragma once

#include "lpe/path_log.h"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace lpe::log_io {

/// The fixed part of a version-2 band: y0, y1 (u32 each) and the entry count (u64).
constexpr std::size_t kBandHeaderV2 = 16;

/// Rows [y, y_end) of the window in the version-2 layout, into `out` (its storage reused). Each
/// pixel's entries are written in increasing key order; a pixel that is not in that order
/// already (a PathLog built by hand) is sorted, and repeated keys summed. Throws std::bad_alloc
/// when memory runs out.
void encode_band_v2(const PathLog& log, int y, int y_end, std::string& out);

/// What a version-2 band's header says: its rows and entries.
struct BandShape {
    int y0 = 0, y1 = 0;
    std::uint64_t entries = 0;
    std::size_t pixels = 0;
};

/// Reads a version-2 band's header and checks that the payload has exactly the size the
/// header implies for a window `width` pixels wide.
bool read_band_shape_v2(std::string_view raw, std::size_t width, BandShape& shape);

/// Where a decoded band goes: slices of the log's arrays, sized from the band's shape.
struct BandSlices {
    float* alpha;               ///< shape.pixels
    std::uint64_t* offsets;     ///< shape.pixels: the first entry of each pixel, absolute
    std::uint64_t first_entry;  ///< offset of the band's first entry in the log
    std::uint32_t* keys;        ///< shape.entries
    LogValue* values;           ///< shape.entries
};

/// Decodes a version-2 band (whose shape was read) into `out`, checking every key against
/// `key_count` and every value for being finite, and that the counts add up to the entries.
/// False with `why` (what is wrong) otherwise.
bool decode_band_v2(std::string_view raw,
                    const BandShape& shape,
                    std::uint32_t key_count,
                    const BandSlices& out,
                    std::string& why);

/// A version-1 band, decoded. Each pixel's entries are put in increasing key order and repeated
/// keys summed, as the in-memory log keeps them.
struct DecodedBandV1 {
    int y0 = 0, y1 = 0;
    std::vector<float> alpha;
    std::vector<std::uint32_t> counts;
    std::vector<std::uint32_t> keys;
    std::vector<LogValue> values;
    std::uint64_t file_entries = 0;  ///< as the file has them, repeats included
};

/// Decodes a version-1 band for a window `width` pixels wide, `y1` its last row. False with
/// `why` on a malformed band.
bool decode_band_v1(std::string_view raw,
                    std::size_t width,
                    int y1,
                    std::uint32_t key_count,
                    DecodedBandV1& band,
                    std::string& why);

/// Sorts `entries` by key and sums repeated keys in the order they come (the in-memory log's
/// order within a pixel).
void canonicalize_pixel(std::vector<std::pair<std::uint32_t, LogValue>>& entries);

}  // namespace lpe::log_io
