// Recording a render's path log: each thread follows its paths' keys in a PathKeyCache and sums
// contributions into PathLogTiles, which assemble_log() (lpe/path_log.h) turns into the log.
#pragma once

#include "lpe/log_value.h"
#include "lpe/path_key.h"

#include <emmintrin.h>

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
    /// (cache key id, sum) per pixel, pixels in row order, each pixel's in increasing cache id
    /// (sorted as the pixel ends, so that assembling has a pixel to sort only where the log's
    /// ids are in another order than the cache's).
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
    /// renderer calls it at every vertex, and a known step is a scan of the prefix's node.
    Prefix extend(Prefix prefix, KindId kind) {
        const std::uint32_t* next = find_step(prefix, kind, false);
        return next != nullptr ? *next : extend_new(prefix, kind);
    }
    /// Adds a contribution of pixel (x, y) of the tile: the path `prefix`, then `scatter` (the
    /// lobe of a light sample; kNoKind for none), then `emitter`. Inline up to the sum, which
    /// is where almost every contribution ends: a key already in the pixel.
    void add(int x, int y, Prefix prefix, KindId scatter, KindId emitter, LogValue value) {
        if (x != m_pixel_x || y != m_pixel_y) {
            start_pixel(x, y);
        }
        // The key is (the prefix extended by the lobe, the emitter): two node scans, the
        // first of a line the path has just used.
        if (scatter != kNoKind) {
            prefix = extend(prefix, scatter);
        }
        const std::uint32_t* found = find_step(prefix, emitter, true);
        const std::uint32_t id = found != nullptr ? *found : key_new(prefix, emitter);
        const KeyState& key = m_keys[id];
        if (key.tile == m_tile_number && key.entry >= m_pixel_first_entry) {
            // The key's entry in this pixel: entries only grow within a tile, so one at or
            // past the pixel's first is this pixel's.
            LogValue& sum = m_tile->entries[key.entry].second;
            sum.r += value.r, sum.g += value.g, sum.b += value.b;
            return;
        }
        new_entry(id, value);
    }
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
    // What the cache knows of a prefix's steps: for a scattering kind, the prefix the path
    // extends to; for an emitter, the key (prefix, emitter). Prefix p's steps are in node p
    // and, past kNodeSteps, in overflow nodes chained from it, in the order learned (so a
    // short prefix's common steps come first). Indexed by the prefix id, one 64-byte line:
    // what a path looks up at a vertex is one line, found without hashing. (A hash table of
    // steps, even one placing a prefix's steps together, probed 3 slots per lookup and missed
    // the cache more.)
    static constexpr int kNodeSteps = 8;
    struct alignas(64) Node {
        KindId kinds[kNodeSteps] = {};          ///< one 16-byte vector (first in the line, aligned)
        std::uint32_t values[kNodeSteps] = {};  ///< the next prefix, or the key's id
        std::uint32_t next = 0;                 ///< 1 + the overflow node's index; 0: none
        std::uint8_t count = 0;
        std::uint8_t emitters = 0;  ///< bit i: step i is an emitter's (values[i] a key id)
    };
    // A key's state in the tile being filled.
    struct KeyState {
        std::uint32_t tile = 0;   ///< the number of the last tile that listed the key
        std::uint32_t entry = 0;  ///< its entry in that tile (the latest)
    };

    // The step (prefix, kind), an emitter's or a scattering kind's, or null. The kinds of a
    // node are compared all at once (SSE2, which every x86-64 has).
    const std::uint32_t* find_step(Prefix prefix, KindId kind, bool emitter) const {
        const Node* node = &m_nodes[prefix];
        const __m128i wanted = _mm_set1_epi16(static_cast<short>(kind));
        for (;;) {
            const __m128i kinds = _mm_load_si128(reinterpret_cast<const __m128i*>(node->kinds));
            const __m128i equal = _mm_cmpeq_epi16(kinds, wanted);
            unsigned match =
                unsigned(_mm_movemask_epi8(_mm_packs_epi16(equal, _mm_setzero_si128())));
            match &= (1u << node->count) - 1;
            match &= emitter ? node->emitters : ~unsigned(node->emitters);
            if (match != 0) {
                return &node->values[__builtin_ctz(match)];
            }
            if (node->next == 0) {
                return nullptr;
            }
            node = &m_overflow[node->next - 1];
        }
    }
    void add_step(Prefix prefix, KindId kind, bool emitter, std::uint32_t value);
    Prefix extend_new(Prefix prefix, KindId kind);
    Prefix add_prefix(const std::vector<KindId>& words);
    Prefix intern(const std::vector<KindId>& words);
    std::uint32_t key_new(Prefix prefix, KindId emitter);
    void start_pixel(int x, int y);
    void sort_pixel();
    void new_entry(std::uint32_t id, LogValue value);

    int m_k;
    // Interned prefixes, each as the u16 words encode_key() writes for its key up to (not
    // including) the emitter, all in one array: prefix p's are [m_prefix_at[p],
    // m_prefix_at[p + 1]). Those that more than one prefix extends to (a middle of two or more
    // vertices; extend_new) are found by content through m_prefix_ids, a table of (hash, id).
    std::vector<KindId> m_prefix_words;
    std::vector<std::uint32_t> m_prefix_at;
    std::vector<std::pair<std::uint32_t, Prefix>> m_prefix_ids;  ///< kNoPrefix: free
    std::size_t m_interned = 0;                                  ///< prefixes in m_prefix_ids
    std::vector<KindId> m_words;                                 ///< scratch for extend_new()
    // Keys: their encodings back to back, key k's at [m_key_at[k], m_key_at[k + 1]).
    std::string m_key_bytes;
    std::vector<std::uint32_t> m_key_at;
    std::vector<Node> m_nodes;     ///< per prefix id
    std::vector<Node> m_overflow;  ///< further steps of prefixes with many
    std::vector<KeyState> m_keys;  ///< per key id
    PathLogTile* m_tile = nullptr;
    std::size_t m_current_pixel = 0;
    int m_pixel_x = 0, m_pixel_y = 0;       ///< the current pixel's coordinates
    std::uint32_t m_pixel_first_entry = 0;  ///< the current pixel's first entry in the tile
    // Each tile begin() starts gets a new number, never 0 (restarted before they wrap): a key
    // whose state has another number has no entry in the tile yet.
    std::uint32_t m_tile_number = 0;
    // The previous tile's sizes, reserved for the next one so that its arrays grow once.
    std::size_t m_previous_entries = 0;
    std::size_t m_previous_keys = 0;
};

}  // namespace lpe
