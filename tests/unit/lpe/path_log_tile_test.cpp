// Tests of the path log's tile builder: keys followed vertex by vertex along a path are the keys
// of the full signatures, ids come in first-seen order, entries sum per pixel and key, and a key
// cache that has filled other tiles fills a tile as a fresh one does.
#include "lpe/path_log.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <vector>

namespace lpe {
namespace {

struct Contribution {
    int x, y;
    std::vector<KindId> scattering;
    KindId emitter;
    float value;
};

// Random paths through a 4x3 tile at (10, 20), pixels in row order, each path recording a
// contribution at some of its vertices, as the renderer's next-event estimation does.
std::vector<Contribution> random_paths(std::mt19937& rng) {
    std::vector<Contribution> out;
    std::uniform_int_distribution<int> kind(1, 6), length(0, 12), emitter(7, 9), coin(0, 2);
    for (int y = 20; y < 23; ++y) {
        for (int x = 10; x < 14; ++x) {
            if (x == 12 && y == 21) {
                continue;  // a pixel without contributions
            }
            for (int path = 0; path < 40; ++path) {
                std::vector<KindId> s;
                const int n = length(rng);
                for (int i = 0; i <= n; ++i) {
                    if (coin(rng) == 0) {
                        out.push_back({x, y, s, KindId(emitter(rng)), float(out.size() % 7)});
                    }
                    s.push_back(KindId(kind(rng)));
                }
            }
        }
    }
    return out;
}

// Adds the contributions as the renderer does: the prefix extended one vertex at a time, the
// last vertex passed as the light sample's lobe when `lobe_last` is set.
void fill(PathKeyCache& cache,
          PathLogTile& tile,
          const std::vector<Contribution>& contributions,
          bool lobe_last) {
    cache.begin(tile);
    for (const Contribution& c : contributions) {
        const std::size_t n = c.scattering.size();
        const bool split = lobe_last && n > 0;
        PathKeyCache::Prefix prefix = PathKeyCache::kCameraPrefix;
        for (std::size_t i = 0; i < (split ? n - 1 : n); ++i) {
            prefix = cache.extend(prefix, c.scattering[i]);
        }
        cache.add(c.x, c.y, prefix, split ? c.scattering.back() : PathKeyCache::kNoKind, c.emitter,
                  LogValue{c.value, 2 * c.value, 0});
    }
    cache.finish();
}

// Checks a filled tile against keys encoded from the whole signatures and sums per pixel.
void expect_tile(const PathLogTile& tile, const std::vector<Contribution>& contributions, int k) {
    // Expected: key ids in first-seen order, sums per (pixel, key).
    std::map<std::string, std::uint32_t> ids;
    std::vector<std::vector<std::pair<std::uint32_t, float>>> expected(12);
    std::vector<KindId> scratch;
    std::string bytes;
    for (const Contribution& c : contributions) {
        encode_signature_key(c.scattering.data(), c.scattering.size(), c.emitter, k, scratch,
                             bytes);
        const std::uint32_t id = ids.try_emplace(bytes, std::uint32_t(ids.size())).first->second;
        auto& pixel = expected[std::size_t((c.y - 20) * 4 + (c.x - 10))];
        auto found =
            std::find_if(pixel.begin(), pixel.end(), [&](const auto& e) { return e.first == id; });
        if (found == pixel.end()) {
            pixel.emplace_back(id, c.value);
        } else {
            found->second += c.value;
        }
    }
    // The tile names keys by the cache's ids; its key list gives them first-seen numbers.
    ASSERT_NE(tile.cache, nullptr);
    ASSERT_EQ(tile.keys.size(), ids.size()) << "k " << k;
    std::map<std::uint32_t, std::uint32_t> first_seen;  // cache id -> expected id
    for (std::uint32_t i = 0; i < tile.keys.size(); ++i) {
        const std::string key(tile.cache->key_bytes(tile.keys[i]));
        ASSERT_EQ(ids.count(key), 1u) << "k " << k << ", key " << i;
        EXPECT_EQ(ids.at(key), i) << "k " << k << ", key " << i;
        EXPECT_TRUE(first_seen.emplace(tile.keys[i], i).second) << "a key listed twice";
    }
    // A pixel's entries come in increasing cache id.
    ASSERT_EQ(tile.pixel_count(), expected.size());
    for (std::size_t p = 0; p < expected.size(); ++p) {
        ASSERT_EQ(tile.pixel_begin[p + 1] - tile.pixel_begin[p], expected[p].size())
            << "k " << k << ", pixel " << p;
        std::map<std::uint32_t, float> sums;  // expected id -> sum
        for (std::size_t e = 0; e < expected[p].size(); ++e) {
            const auto& [id, sum] = tile.entries[tile.pixel_begin[p] + e];
            ASSERT_EQ(first_seen.count(id), 1u) << "an entry's key is not in the tile's list";
            if (e > 0) {
                EXPECT_LT(tile.entries[tile.pixel_begin[p] + e - 1].first, id) << "pixel " << p;
            }
            EXPECT_EQ(sum.g, 2 * sum.r);
            sums[first_seen.at(id)] = sum.r;
        }
        for (const auto& [id, sum] : expected[p]) {
            ASSERT_EQ(sums.count(id), 1u) << "k " << k << ", pixel " << p << ", key " << id;
            EXPECT_EQ(sums.at(id), sum) << "k " << k << ", pixel " << p << ", key " << id;
        }
    }
}

TEST(PathLogTileTest, KeysFollowedAlongAPathAreTheSignaturesKeys) {
    std::mt19937 rng(7);
    const std::vector<Contribution> contributions = random_paths(rng);
    for (int k = 0; k < 8; ++k) {
        for (bool lobe_last : {false, true}) {
            PathKeyCache cache(k);
            PathLogTile tile(10, 20, 14, 23);
            fill(cache, tile, contributions, lobe_last);
            expect_tile(tile, contributions, k);
        }
    }
}

TEST(PathLogTileTest, ACacheThatFilledOtherTilesFillsATileAsAFreshOneDoes) {
    std::mt19937 rng(11);
    const std::vector<Contribution> first = random_paths(rng), second = random_paths(rng);
    for (int k : {0, 2, 6}) {
        PathKeyCache used(k);
        PathLogTile a(10, 20, 14, 23), b(10, 20, 14, 23);
        fill(used, a, first, true);
        fill(used, b, second, false);
        expect_tile(a, first, k);
        expect_tile(b, second, k);
    }
}

TEST(PathLogTileTest, SignaturesAddedWholeMatchPrefixesFollowedAlongThePath) {
    PathKeyCache whole_cache(2), stepped_cache(2);
    PathLogTile whole(0, 0, 1, 1), stepped(0, 0, 1, 1);
    whole_cache.begin(whole);
    stepped_cache.begin(stepped);
    const std::vector<KindId> s = {1, 2, 3, 2, 3, 4, 1};
    for (std::size_t n = 0; n <= s.size(); ++n) {
        whole_cache.add(0, 0, s.data(), n, 5, LogValue{1, 1, 1});
        PathKeyCache::Prefix prefix = PathKeyCache::kCameraPrefix;
        for (std::size_t i = 0; i < n; ++i) {
            prefix = stepped_cache.extend(prefix, s[i]);
        }
        stepped_cache.add(0, 0, prefix, PathKeyCache::kNoKind, 5, LogValue{1, 1, 1});
    }
    whole_cache.finish();
    stepped_cache.finish();
    ASSERT_EQ(whole.keys.size(), stepped.keys.size());
    for (std::size_t i = 0; i < whole.keys.size(); ++i) {
        EXPECT_EQ(whole_cache.key_bytes(whole.keys[i]), stepped_cache.key_bytes(stepped.keys[i]));
    }
    EXPECT_EQ(whole.entries.size(), s.size() + 1);
    EXPECT_EQ(whole.pixel_begin, (std::vector<std::size_t>{0, s.size() + 1}));
}

}  // namespace
}  // namespace lpe
