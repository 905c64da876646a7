// Following path keys vertex by vertex and summing a render's contributions into log tiles.
#include "lpe/path_key_cache.h"

#include "lpe/check.h"

#include <algorithm>

namespace lpe {

namespace {

// A 64-bit hash of a prefix's words (multiply-xor, then a final mix of the high bits down).
std::uint64_t hash_words(const KindId* words, std::size_t n) {
    std::uint64_t h = 0x243f6a8885a308d3ull;
    for (std::size_t i = 0; i < n; ++i) {
        h = (h ^ words[i]) * 0x9e3779b97f4a7c15ull;
    }
    return h ^ (h >> 31);
}

void put16(std::string& out, KindId word) {
    out += char(word & 0xFF);
    out += char((word >> 8) & 0xFF);
}

}  // namespace

PathLogTile::PathLogTile(int x0_, int y0_, int x1_, int y1_)
    : x0(x0_),
      y0(y0_),
      x1(x1_),
      y1(y1_),
      pixel_begin(std::size_t(x1_ - x0_) * std::size_t(y1_ - y0_) + 1, 0),
      alpha(pixel_begin.size() - 1, 0.0f) {}

void PathLogTile::add_alpha(int x, int y, float coverage) {
    alpha[std::size_t(y - y0) * std::size_t(x1 - x0) + std::size_t(x - x0)] += coverage;
}

PathKeyCache::PathKeyCache(int k)
    : m_k(std::max(k, 0)), m_prefix_at{0}, m_prefix_ids(256, {0, kNoPrefix}), m_key_at{0} {
    add_prefix({0, 0, 0, 0});  // kCameraPrefix: no scattering vertex, no middle, no last vertex
}

PathKeyCache::Prefix PathKeyCache::add_prefix(const std::vector<KindId>& words) {
    const std::size_t count = m_prefix_at.size() - 1;
    LPE_CHECK(count < kNoPrefix - 1);  // ids must fit the maps' 64-bit keys
    m_nodes.emplace_back();
    m_prefix_words.insert(m_prefix_words.end(), words.begin(), words.end());
    m_prefix_at.push_back(std::uint32_t(m_prefix_words.size()));
    LPE_CHECK(m_prefix_at.back() == m_prefix_words.size());
    return Prefix(count);
}

PathKeyCache::Prefix PathKeyCache::intern(const std::vector<KindId>& words) {
    // Equal prefixes get one id, so that a (prefix, emitter) pair is new exactly when its key
    // is new to the cache.
    if (2 * (m_interned + 1) > m_prefix_ids.size()) {
        std::vector<std::pair<std::uint32_t, Prefix>> ids(2 * m_prefix_ids.size(), {0, kNoPrefix});
        const std::size_t mask = ids.size() - 1;
        for (const auto& slot : m_prefix_ids) {
            if (slot.second != kNoPrefix) {
                const std::uint32_t at = m_prefix_at[slot.second];
                std::size_t i = hash_words(&m_prefix_words[at], m_prefix_at[slot.second + 1] - at);
                while (ids[i & mask].second != kNoPrefix) {
                    ++i;
                }
                ids[i & mask] = slot;
            }
        }
        m_prefix_ids.swap(ids);
    }
    const std::uint64_t hash = hash_words(words.data(), words.size());
    const auto tag = std::uint32_t(hash >> 32);
    const std::size_t mask = m_prefix_ids.size() - 1;
    for (std::size_t i = std::size_t(hash) & mask;; i = (i + 1) & mask) {
        auto& slot = m_prefix_ids[i];
        if (slot.second == kNoPrefix) {
            slot = {tag, add_prefix(words)};
            ++m_interned;
            return slot.second;
        }
        const std::uint32_t at = m_prefix_at[slot.second];
        if (slot.first == tag && m_prefix_at[slot.second + 1] - at == words.size()
            && std::equal(words.begin(), words.end(), m_prefix_words.begin() + at)) {
            return slot.second;
        }
    }
}

PathKeyCache::Prefix PathKeyCache::extend_new(Prefix prefix, KindId kind) {
    // The key of C v1 .. vn kind from that of C v1 .. vn, as make_key() would build it: exact
    // up to K + 1 vertices; beyond, the first K, the kinds and length of the middle, the last.
    // The words are encode_key()'s: p, the p prefix kinds, m, the m middle kinds (sorted), the
    // middle length, the last kind + 1 (0 for an exact key).
    //
    // Only a prefix with a middle of two or more vertices can be reached from two different
    // prefixes (two middles and last vertices can give one set of kinds): an exact prefix has
    // exactly one parent, its words less the last kind, and so has a prefix with a middle of
    // one vertex (the exact prefix of K + 1 vertices). A step not learned yet therefore leads to
    // a new prefix unless the path is past K + 2 vertices, and only those prefixes are looked
    // up by content (at max depth K + 2 or less, none is).
    const KindId* w = &m_prefix_words[m_prefix_at[prefix]];
    const std::size_t p = w[0];
    const KindId* first = w + 1;
    const std::size_t m = w[1 + p];
    const KindId* middle = w + 2 + p;
    const KindId length = w[2 + p + m];
    const KindId last_plus_one = w[3 + p + m];
    const auto k = std::size_t(m_k);
    std::vector<KindId>& out = m_words;
    out.clear();
    Prefix id = kNoPrefix;
    if (last_plus_one == 0 && p + 1 <= k + 1) {
        out.push_back(KindId(p + 1));
        out.insert(out.end(), first, first + p);
        out.push_back(kind);
        out.insert(out.end(), {0, 0, 0});
        id = add_prefix(out);
    } else if (last_plus_one == 0) {
        // K + 2 vertices: the first K stay, the next is the middle, `kind` the last.
        out.push_back(KindId(k));
        out.insert(out.end(), first, first + k);
        out.insert(out.end(), {1, first[k], 1, KindId(kind + 1)});
        id = add_prefix(out);
    } else {
        const auto last = KindId(last_plus_one - 1);
        const KindId* at = std::lower_bound(middle, middle + m, last);
        const bool known = at != middle + m && *at == last;
        LPE_CHECK(length < 0xFFFF);
        out.push_back(KindId(p));
        out.insert(out.end(), first, first + p);
        out.push_back(KindId(known ? m : m + 1));
        out.insert(out.end(), middle, at);
        if (!known) {
            out.push_back(last);
        }
        out.insert(out.end(), at, middle + m);
        out.insert(out.end(), {KindId(length + 1), KindId(kind + 1)});
        id = intern(out);
    }
    add_step(prefix, kind, false, id);
    return id;
}

void PathKeyCache::add_step(Prefix prefix, KindId kind, bool emitter, std::uint32_t value) {
    Node* node = &m_nodes[prefix];
    while (node->next != 0) {
        node = &m_overflow[node->next - 1];
    }
    if (node->count == kNodeSteps) {
        LPE_CHECK(m_overflow.size() < ~std::uint32_t(0));
        m_overflow.emplace_back();  // may move the overflow nodes: find the chain's end again
        const auto next = std::uint32_t(m_overflow.size());
        node = &m_nodes[prefix];
        while (node->next != 0) {
            node = &m_overflow[node->next - 1];
        }
        node->next = next;
        node = &m_overflow.back();
    }
    node->kinds[node->count] = kind;
    node->values[node->count] = value;
    node->emitters |= std::uint8_t(unsigned(emitter) << node->count);
    ++node->count;
}

std::uint32_t PathKeyCache::key_new(Prefix prefix, KindId emitter) {
    const auto id = std::uint32_t(key_count());
    for (std::uint32_t i = m_prefix_at[prefix]; i < m_prefix_at[prefix + 1]; ++i) {
        put16(m_key_bytes, m_prefix_words[i]);
    }
    put16(m_key_bytes, emitter);
    m_key_at.push_back(std::uint32_t(m_key_bytes.size()));
    LPE_CHECK(m_key_at.back() == m_key_bytes.size() && id < ~std::uint32_t(0));
    m_keys.emplace_back();
    add_step(prefix, emitter, true, id);
    return id;
}

void PathKeyCache::begin(PathLogTile& tile) {
    m_tile = &tile;
    tile.cache = this;
    tile.entries.reserve(m_previous_entries + m_previous_entries / 8);
    tile.keys.reserve(m_previous_keys + m_previous_keys / 8);
    // A new tile number; restart them before they wrap, so that no key seems listed.
    if (m_tile_number == ~std::uint32_t(0)) {
        for (KeyState& key : m_keys) {
            key.tile = 0;
        }
        m_tile_number = 0;
    }
    ++m_tile_number;
    m_current_pixel = 0;
    m_pixel_x = tile.x0, m_pixel_y = tile.y0;
    m_pixel_first_entry = 0;
}

void PathKeyCache::sort_pixel() {
    // While the pixel's entries are in the core's cache. The keys' states may point into them
    // still, but no further contribution is the pixel's, and the next pixel's entries start past
    // them.
    auto& entries = m_tile->entries;
    std::sort(entries.begin() + std::ptrdiff_t(m_pixel_first_entry), entries.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
}

void PathKeyCache::start_pixel(int x, int y) {
    PathLogTile& tile = *m_tile;
    const std::size_t pixel =
        std::size_t(y - tile.y0) * std::size_t(tile.x1 - tile.x0) + std::size_t(x - tile.x0);
    LPE_CHECK(pixel >= m_current_pixel);
    sort_pixel();
    // Pixels skipped since the current one (no contributions) get empty ranges.
    for (std::size_t p = m_current_pixel + 1; p <= pixel; ++p) {
        tile.pixel_begin[p] = tile.entries.size();
    }
    m_current_pixel = pixel;
    m_pixel_x = x, m_pixel_y = y;
    m_pixel_first_entry = std::uint32_t(tile.entries.size());
}

void PathKeyCache::new_entry(std::uint32_t id, LogValue value) {
    PathLogTile& tile = *m_tile;
    KeyState& key = m_keys[id];
    if (key.tile != m_tile_number) {
        key.tile = m_tile_number;
        tile.keys.push_back(id);  // the key's first entry in this tile
    }
    LPE_CHECK(tile.entries.size() < ~std::uint32_t(0));
    key.entry = std::uint32_t(tile.entries.size());
    tile.entries.emplace_back(id, value);
}

void PathKeyCache::add(
    int x, int y, const KindId* scattering, std::size_t n, KindId emitter, LogValue value) {
    Prefix prefix = kCameraPrefix;
    for (std::size_t i = 0; i < n; ++i) {
        prefix = extend(prefix, scattering[i]);
    }
    add(x, y, prefix, kNoKind, emitter, value);
}

void PathKeyCache::finish() {
    sort_pixel();
    // Closes the ranges of the last pixel and of any after it without contributions.
    for (std::size_t p = m_current_pixel + 1; p <= m_tile->pixel_count(); ++p) {
        m_tile->pixel_begin[p] = m_tile->entries.size();
    }
    m_previous_entries = m_tile->entries.size();
    m_previous_keys = m_tile->keys.size();
    m_tile = nullptr;
}

}  // namespace lpe
