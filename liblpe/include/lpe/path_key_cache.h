// Recording a render's path log: each thread follows its paths' keys in a PathKeyCache and sums
// contributions into PathLogTiles, which assemble_log() (lpe/path_log.h) turns into the log.
#pragma once

#include "lpe/log_value.h"
#include "lpe/path_key.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace lpe {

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
/// grows (extend() per scattering vertex), so that a contribution costs a lookup of
/// (prefix, lobe) and one of (prefix, emitter), and no key is encoded or hashed per
/// contribution. What the cache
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
    static constexpr Prefix kNoPrefix = ~Prefix(0);
    /// The prefix of a path with no scattering vertex yet (the camera alone).
    static constexpr Prefix kCameraPrefix = 0;
    /// "No vertex" for add()'s `scatter`: no kind table holds 65536 kinds.
    static constexpr KindId kNoKind = 0xFFFF;

    /// A cache for keys with prefix length `k` (K; negative is taken as 0).
    explicit PathKeyCache(int k);

    /// Starts filling `tile`, which must outlive finish(). Contributions of a pixel come
    /// together, pixels in row order (as the renderer traces them).
    void begin(PathLogTile& tile);
    /// The prefix of the path that adds the scattering vertex `kind` to `prefix`. Inline: the
    /// renderer calls it at every vertex, and a known step is one probe.
    Prefix extend(Prefix prefix, KindId kind) {
        const Step* step = m_steps.find(step_key(prefix, kind, false));
        return step != nullptr ? step->value : extend_new(prefix, kind);
    }
    /// Adds a contribution of pixel (x, y) of the tile: the path `prefix`, then `scatter` (the
    /// lobe of a light sample; kNoKind for none), then `emitter`.
    void add(int x, int y, Prefix prefix, KindId scatter, KindId emitter, LogValue value);
    /// The same for the signature C scattering[0..n) emitter.
    void add(int x, int y, const KindId* scattering, std::size_t n, KindId emitter, LogValue value);
    /// Ends the tile after its last contribution: closes the last pixels' ranges.
    void finish();

    /// The keys the cache has numbered, and the encoding (encode_key()) of key `id`; the view
    /// is valid until the cache next learns a key.
    std::size_t key_count() const { return m_key_at.size() - 1; }
    std::string_view key_bytes(std::uint32_t id) const {
        return std::string_view(m_key_bytes).substr(m_key_at[id], m_key_at[id + 1] - m_key_at[id]);
    }

private:
    // What the cache knows of one (prefix, kind): for a scattering kind, the prefix the path
    // extends to; for an emitter, the key (prefix, emitter), and where that key sits in the
    // tile being filled.
    struct Step {
        std::uint64_t key;    ///< step_key(); kEmpty where the slot is free
        std::uint32_t value;  ///< the next prefix, or the key's id
        std::uint32_t pixel;  ///< a key's: a stamp of m_pixel_stamp's; 0: none yet
        std::uint32_t entry;  ///< a key's: its entry in the tile, when `pixel` is current
    };
    static constexpr std::uint64_t kEmpty = ~std::uint64_t(0);  ///< no step key is all ones

    // An open-addressing table of steps, linear probing, at most half full. Steps of one prefix
    // have their home slots within 8 of each other, so the steps a path takes at a vertex (the
    // lobes it extends by, the emitters it reaches there) usually share a cache line or two:
    // the table outgrows the L2 cache, and one probe per vertex and per contribution made
    // these probes the log's largest cost.
    class StepTable {
    public:
        StepTable();
        Step* find(std::uint64_t key) {
            const std::size_t mask = m_slots.size() - 1;
            for (std::size_t i = home(key, mask);; i = (i + 1) & mask) {
                Step& slot = m_slots[i];
                if (slot.key == key) {
                    return &slot;
                }
                if (slot.key == kEmpty) {
                    return nullptr;
                }
            }
        }
        /// Adds an absent key; the reference is valid until the next insert().
        Step& insert(std::uint64_t key, std::uint32_t value);
        std::vector<Step>& slots() { return m_slots; }

    private:
        static std::size_t home(std::uint64_t key, std::size_t mask) {
            // Fibonacci hashing of the prefix, plus the kind's low three bits.
            return std::size_t((((key >> 17) * 0x9e3779b97f4a7c15ull) >> 32) + (key & 7)) & mask;
        }
        void grow();
        std::vector<Step> m_slots;  ///< never empty, a power of two
        std::size_t m_size = 0;
    };

    // The steps' keys: the prefix, whether the kind is an emitter (so that a scattering kind
    // and an emitter kind with the same id, which no kind table has, still differ), the kind.
    // Prefix ids stay below 2^32 - 1, so no key is all ones.
    static std::uint64_t step_key(Prefix prefix, KindId kind, bool emitter) {
        return (std::uint64_t(prefix) << 17) | (std::uint64_t(emitter) << 16) | kind;
    }

    Prefix extend_new(Prefix prefix, KindId kind);
    Prefix intern(const std::vector<KindId>& words);
    Step& key_new(Prefix prefix, KindId emitter);
    void start_pixel(std::size_t pixel);

    int m_k;
    // Interned prefixes, each as the u16 words encode_key() writes for its key up to (not
    // including) the emitter, all in one array: prefix p's are [m_prefix_at[p],
    // m_prefix_at[p + 1]). Found by content through m_prefix_ids, a table of (hash, id).
    std::vector<KindId> m_prefix_words;
    std::vector<std::uint32_t> m_prefix_at;
    std::vector<std::pair<std::uint32_t, Prefix>> m_prefix_ids;  ///< kNoPrefix: free
    std::vector<KindId> m_words;                                 ///< scratch for extend_new()
    // Keys: their encodings back to back, key k's at [m_key_at[k], m_key_at[k + 1]).
    std::string m_key_bytes;
    std::vector<std::uint32_t> m_key_at;
    StepTable m_steps;
    PathLogTile* m_tile = nullptr;
    std::size_t m_current_pixel = 0;
    // Each pixel a tile starts gets a new stamp, never reused (until they wrap, when every slot
    // is cleared): a key whose slot has a stamp below the tile's first has no entry in the tile.
    std::uint32_t m_pixel_stamp = 0;
    std::uint32_t m_tile_first_stamp = 0;
    // The previous tile's sizes, reserved for the next one so that its arrays grow once.
    std::size_t m_previous_entries = 0;
    std::size_t m_previous_keys = 0;
};

}  // namespace lpe
