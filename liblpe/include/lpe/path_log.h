// The path log: for every pixel of a render, the summed RGB of each distinct path key, with the
// tables that give the keys meaning. Written by lpe-render --log, read by lpe-comp; the file
// format is in docs/pathlog.md.
#pragma once

#include "lpe/alphabet.h"
#include "lpe/diagnostic.h"
#include "lpe/log_precision.h"
#include "lpe/path_key.h"

#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace lpe {

/// Scene-linear RGB, as the renderer sums it.
struct LogValue {
    float r = 0, g = 0, b = 0;
};

/// What a log describes: the shot, the render settings and the vertex kinds.
struct PathLogInfo {
    int width = 0, height = 0;           ///< the full frame
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< the rendered window [x0, x1) x [y0, y1)
    int sample_begin = 0, sample_end = 0;
    int prefix_length = 0;  ///< K: scattering vertices kept exactly at the start of a key
    int max_depth = 0;
    std::uint64_t seed = 0;
    std::string integrator;
    std::string sampler;  ///< "sobol" or "independent"
    std::string scene;
    /// The values' precision: a log written with fewer than kFullMantissaBits has every R, G and
    /// B sum rounded to this many mantissa bits (round_to_mantissa_bits; the writer rounds).
    int mantissa_bits = kFullMantissaBits;
    KindId camera = 0;
    VertexKindTable kinds;

    int samples() const { return sample_end - sample_begin; }
    int window_width() const { return x1 - x0; }
    int window_height() const { return y1 - y0; }
    std::size_t window_pixels() const { return std::size_t(x1 - x0) * std::size_t(y1 - y0); }
};

/// A whole log in memory. Pixels of the window in row order; pixel p's entries are
/// [offsets[p], offsets[p + 1]), in increasing key id (each key at most once per pixel): the
/// order assemble_log, merge_path_logs and read_path_log give, and the file stores.
struct PathLog {
    PathLogInfo info;
    std::vector<PathKey> keys;
    std::vector<std::uint64_t> offsets;  ///< window_pixels() + 1
    std::vector<std::uint32_t> entry_keys;
    std::vector<LogValue> entry_values;  ///< sums over the samples
    std::vector<float> alpha;            ///< per pixel: sum of camera-ray coverage
};

class PathKeyCache;

/// One tile of a render's log: per pixel, contributions summed by key. Filled through a
/// PathKeyCache, whose key ids it holds (so the cache must outlive the tile's assembly);
/// assemble_log() maps them to the log's table.
struct PathLogTile {
    PathLogTile(int x0, int y0, int x1, int y1);

    void add_alpha(int x, int y, float coverage);
    /// Entries of pixel p (row order in the tile) are [pixel_begin[p], pixel_begin[p + 1]).
    std::size_t pixel_count() const { return pixel_begin.size() - 1; }

    int x0, y0, x1, y1;
    const PathKeyCache* cache = nullptr;  ///< the cache that filled the tile; its ids are used
    std::vector<std::uint32_t> keys;      ///< the cache's ids of the tile's keys, first seen first
    /// (cache key id, sum) per pixel, pixels in row order, keys in first-seen order per pixel.
    std::vector<std::pair<std::uint32_t, LogValue>> entries;
    std::vector<std::size_t> pixel_begin;
    std::vector<float> alpha;
};

/// Records contributions into path log tiles. The renderer follows each path's key as the path
/// grows (extend() per scattering vertex), so that a contribution costs one lookup of
/// (prefix, lobe, emitter) and no key is encoded or hashed per contribution. What the cache
/// learns of keys it keeps from tile to tile, and tiles name keys by the cache's ids, so that
/// assembling a log hashes each key once per cache rather than once per tile; which keys a
/// tile holds, in which order and with which sums, does not depend on what the cache saw
/// before. One per thread, filling one tile at a time.
class PathKeyCache {
public:
    /// What the cache has interned of a path's scattering vertices: the part of a key before
    /// its emitter (the first K vertices exactly, then the kinds, length and last vertex of the
    /// rest). Ids belong to this cache.
    using Prefix = std::uint32_t;
    /// The prefix of a path with no scattering vertex yet (the camera alone).
    static constexpr Prefix kCameraPrefix = 0;
    /// "No vertex" for add()'s `scatter`: no kind table holds 65536 kinds.
    static constexpr KindId kNoKind = 0xFFFF;

    /// A cache for keys with prefix length `k` (K; negative is taken as 0).
    explicit PathKeyCache(int k);

    /// Starts filling `tile`, which must outlive finish(). Contributions of a pixel come
    /// together, pixels in row order (as the renderer traces them).
    void begin(PathLogTile& tile);
    /// The prefix of the path that adds the scattering vertex `kind` to `prefix`.
    Prefix extend(Prefix prefix, KindId kind);
    /// Adds a contribution of pixel (x, y) of the tile: the path `prefix`, then `scatter` (the
    /// lobe of a light sample; kNoKind for none), then `emitter`.
    void add(int x, int y, Prefix prefix, KindId scatter, KindId emitter, LogValue value);
    /// The same for the signature C scattering[0..n) emitter.
    void add(int x, int y, const KindId* scattering, std::size_t n, KindId emitter, LogValue value);
    /// Ends the tile after its last contribution: closes the last pixels' ranges.
    void finish();

    /// The keys the cache has numbered, and the encoding (encode_key()) of key `id`.
    std::size_t key_count() const { return m_key_bytes.size(); }
    std::string_view key_bytes(std::uint32_t id) const { return m_key_bytes[id]; }

private:
    // An open-addressing map from 64-bit keys to ids: the lookups made per contribution and per
    // vertex, without allocating per entry or hashing strings.
    class IdMap {
    public:
        static constexpr std::uint32_t kAbsent = ~std::uint32_t(0);
        std::uint32_t find(std::uint64_t key) const;
        void insert(std::uint64_t key, std::uint32_t id);  ///< key must be absent

    private:
        // A key and its id side by side: a probe touches one cache line, not two (the maps
        // outgrow the L2 cache, and a lookup per contribution made them a visible cost).
        struct Slot {
            std::uint64_t key;  ///< kEmpty where the slot is free
            std::uint32_t id;
        };
        void grow();
        std::vector<Slot> m_slots;
        std::size_t m_size = 0;
    };

    // Where a key sits in the tile being filled: the stamp of the pixel it last had an entry
    // in, and that entry's index in the tile. Eight bytes per key, apart from the key's bytes,
    // because add() touches one of these per contribution.
    struct KeySlot {
        std::uint32_t pixel = 0;  ///< a stamp of m_pixel_stamp's; 0: none yet
        std::uint32_t entry = 0;
    };

    Prefix intern(PathKey&& prefix);
    std::uint32_t key_of(Prefix prefix, KindId emitter);
    void start_pixel(std::size_t pixel);

    int m_k;
    // Interned prefixes: the key with its emitter unset, and its encoding without the emitter.
    std::vector<PathKey> m_prefixes;
    std::vector<std::string> m_prefix_bytes;
    std::unordered_map<std::string, Prefix> m_prefix_ids;
    std::vector<std::string> m_key_bytes;  ///< per key id, the encoded key
    std::vector<KeySlot> m_key_slots;      ///< per key id
    IdMap m_next;                          ///< (prefix, kind) -> prefix
    IdMap m_key_of;                        ///< (prefix, emitter) -> key
    IdMap m_contribution;                  ///< (prefix, scatter, emitter) -> key
    PathLogTile* m_tile = nullptr;
    std::size_t m_current_pixel = 0;
    // Each pixel a tile starts gets a new stamp, never reused (until they wrap, when every slot
    // is cleared): a key whose slot has a stamp below the tile's first has no entry in the tile.
    std::uint32_t m_pixel_stamp = 0;
    std::uint32_t m_tile_first_stamp = 0;
    // The previous tile's sizes, reserved for the next one so that its arrays grow once.
    std::size_t m_previous_entries = 0;
    std::size_t m_previous_keys = 0;
    std::string m_scratch;
};

/// Builds the log from tiles given in a fixed order (key ids by first appearance in that
/// order, so the log is the same for any thread count), on up to `nthreads` threads (0: all
/// cores; the log does not depend on it). The caches that filled the tiles must still exist.
PathLog assemble_log(PathLogInfo info, const std::vector<PathLogTile>& tiles, int nthreads = 0);

/// Writes the log in format version 2 (temporary file, then rename), compressing its bands on
/// up to `nthreads` threads (0: all cores); the bytes are the same for any thread count. A pixel
/// whose entries are not in increasing key order is written sorted, repeated keys summed. With
/// info.mantissa_bits below kFullMantissaBits every value is written rounded to it.
/// Returns the errors, empty on success.
std::vector<Diagnostic> write_path_log(const PathLog& log,
                                       const std::string& path,
                                       int nthreads = 0);
/// Reads and validates a log of format version 1 or 2: any truncation, corruption or
/// inconsistency is an error naming what is wrong and where. The bands are inflated and decoded
/// on up to `nthreads` threads (0: all cores); the log read is the same for any thread count.
Expected<PathLog> read_path_log(const std::string& path, int nthreads = 0);
/// Whether the file starts like a path log (its magic), to tell logs from EXRs by their bytes.
bool is_path_log_file(const std::string& path);

/// Combines logs of the same shot rendered with disjoint sample ranges (same window) or
/// disjoint windows (same samples) into the log a single render would have written. Refuses
/// logs of different shots, settings or kind tables with a message naming the difference. Logs
/// of different precisions merge at the coarsest one: the result's mantissa_bits is the least
/// of the inputs' (its values are rounded to it when written).
Expected<PathLog> merge_path_logs(const std::vector<PathLog>& logs);

/// One AOV evaluated from a log: the certainly matching energy per pixel, and what is ambiguous.
struct LogAov {
    std::vector<LogValue> image;  ///< per window pixel, sums over the samples
    /// Energy of keys the expression is unsure about, per window pixel; empty when exact().
    std::vector<LogValue> ambiguous;
    double luminance = 0;            ///< total luminance of the entries summed into `image`
    double ambiguous_luminance = 0;  ///< total luminance of those summed into `ambiguous`
    std::size_t ambiguous_keys = 0;  ///< distinct keys of the entries summed into `ambiguous`
    bool exact() const { return ambiguous_keys == 0; }
};

/// Every key of a log certified against each of n expressions, once: whether the expression
/// takes the key (Yes), leaves it (No) or cannot tell from the key alone (Ambiguous). Keys are
/// certified in parallel on up to `nthreads` threads (0: all cores); the table does not depend
/// on the thread count. Evaluation and the energy report share one table, so no key is
/// certified twice.
class KeyVerdicts {
public:
    KeyVerdicts(const PathLog& log,
                const std::vector<const CompiledExpression*>& expressions,
                int nthreads = 0);

    std::size_t expressions() const { return m_n; }
    Verdict verdict(std::size_t key, std::size_t expression) const {
        const std::uint64_t* bits = m_bits.data() + key * m_words;
        const std::size_t unsure = m_n + expression;
        return (bits[expression / 64] >> (expression % 64)) & 1 ? Verdict::Yes
               : (bits[unsure / 64] >> (unsure % 64)) & 1       ? Verdict::Ambiguous
                                                                : Verdict::No;
    }
    /// Whether expression j is unsure about any key of the log.
    bool ever_unsure(std::size_t j) const { return m_ever_unsure[j] != 0; }

    /// The table as the entry pass reads it: with n expressions there are 2n targets, target
    /// j < n expression j's image, target n + j its ambiguous part; key k's bit set over the
    /// targets is words() words from table() + k * words() (target t is bit t % 64 of word
    /// t / 64), so that an entry visits only the targets it adds to.
    std::size_t words() const { return m_words; }
    const std::uint64_t* table() const { return m_bits.data(); }
    /// The bits of the ambiguous targets.
    const std::uint64_t* unsure_mask() const { return m_unsure_mask.data(); }

    /// Calls f(j) for each expression j unsure about key k.
    template <typename F>
    void for_each_unsure(std::size_t k, const F& f) const {
        const std::uint64_t* bits = m_bits.data() + k * m_words;
        for (std::size_t w = 0; w < m_words; ++w) {
            for (std::uint64_t m = bits[w] & m_unsure_mask[w]; m != 0; m &= m - 1) {
                f(w * 64 + std::size_t(__builtin_ctzll(m)) - m_n);
            }
        }
    }

private:
    std::size_t m_n;
    std::size_t m_words;
    std::vector<std::uint64_t> m_bits;
    std::vector<std::uint64_t> m_unsure_mask;
    std::vector<std::uint8_t> m_ever_unsure;
};

/// Evaluates compiled expressions over every entry of the log; result i is expressions[i]'s.
/// Each key is certified once per expression, then one pass over the entries serves every
/// expression, pixel rows on up to `nthreads` threads (0: all cores). A pixel's sums run over
/// its entries in log order; a luminance total sums each row's entries in order, then the rows
/// in order. So the results do not depend on the thread count, nor on which expressions are
/// evaluated together.
std::vector<LogAov> evaluate_log(const PathLog& log,
                                 const std::vector<const CompiledExpression*>& expressions,
                                 int nthreads = 0);
/// The same, with the keys already certified: result i is expression i of `verdicts`, which
/// must have been built from this log.
std::vector<LogAov> evaluate_log(const PathLog& log, const KeyVerdicts& verdicts, int nthreads = 0);
/// One expression: the same as its entry in a call with several.
LogAov evaluate_log(const PathLog& log, const CompiledExpression& expression, int nthreads = 0);
/// The beauty: every entry, per window pixel, pixel rows on up to `nthreads` threads.
std::vector<LogValue> log_beauty(const PathLog& log, int nthreads = 0);

}  // namespace lpe
