// Tests of assemble_log: the log built from render tiles does not depend on which key caches
// filled the tiles, in which order the caches met them (or the tiles), nor on the threads that
// assemble it; and it holds what the contributions add up to, keys numbered by first appearance.
#include "lpe/path_log.h"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <string>
#include <vector>

namespace lpe {
namespace {

struct Contribution {
    int x, y;
    std::vector<KindId> scattering;
    KindId emitter;
    float value;
};

constexpr int kK = 2;

// Random paths through the pixels [x0, x0 + 4) x [0, 3), a few pixels left without any.
std::vector<Contribution> random_paths(std::mt19937& rng, int x0) {
    std::vector<Contribution> out;
    std::uniform_int_distribution<int> kind(1, 5), length(0, 7), emitter(6, 7), count(0, 12);
    for (int y = 0; y < 3; ++y) {
        for (int x = x0; x < x0 + 4; ++x) {
            const int paths = (x + y) % 5 == 0 ? 0 : count(rng);
            for (int path = 0; path < paths; ++path) {
                std::vector<KindId> s(std::size_t(length(rng)));
                for (KindId& k : s) {
                    k = KindId(kind(rng));
                }
                out.push_back({x, y, s, KindId(emitter(rng)), float(1 + out.size() % 5)});
            }
        }
    }
    return out;
}

void fill(PathKeyCache& cache, PathLogTile& tile, const std::vector<Contribution>& contributions) {
    cache.begin(tile);
    for (const Contribution& c : contributions) {
        tile.add_alpha(c.x, c.y, 0.5f);
        cache.add(c.x, c.y, c.scattering.data(), c.scattering.size(), c.emitter,
                  LogValue{c.value, 0, -c.value});
    }
    cache.finish();
}

PathLogInfo window_info() {
    PathLogInfo info;
    info.width = 8, info.height = 3;
    info.x0 = 0, info.y0 = 0, info.x1 = 8, info.y1 = 3;
    info.sample_begin = 0, info.sample_end = 1;
    info.prefix_length = kK;
    return info;
}

void expect_same(const PathLog& a, const PathLog& b, const std::string& what) {
    EXPECT_EQ(a.keys, b.keys) << what;
    EXPECT_EQ(a.offsets, b.offsets) << what;
    EXPECT_EQ(a.entry_keys, b.entry_keys) << what;
    ASSERT_EQ(a.entry_values.size(), b.entry_values.size()) << what;
    for (std::size_t e = 0; e < a.entry_values.size(); ++e) {
        EXPECT_EQ(a.entry_values[e].r, b.entry_values[e].r) << what << ", entry " << e;
        EXPECT_EQ(a.entry_values[e].b, b.entry_values[e].b) << what << ", entry " << e;
    }
    EXPECT_EQ(a.alpha, b.alpha) << what;
}

TEST(PathLogAssembleTest, TheLogDoesNotDependOnTheCachesNorTheThreads) {
    std::mt19937 rng(3);
    const std::vector<Contribution> left = random_paths(rng, 0), right = random_paths(rng, 4);
    const std::vector<Contribution> elsewhere = random_paths(rng, 0);

    // One cache fills both tiles in order.
    PathKeyCache one(kK);
    std::vector<PathLogTile> single{{0, 0, 4, 3}, {4, 0, 8, 3}};
    fill(one, single[0], left);
    fill(one, single[1], right);
    const PathLog reference = assemble_log(window_info(), single, 1);

    // Two caches, the second tile filled first, by a cache that filled another tile before.
    PathKeyCache first(kK), second(kK);
    PathLogTile scratch(0, 0, 4, 3);
    fill(first, scratch, elsewhere);
    std::vector<PathLogTile> split{{0, 0, 4, 3}, {4, 0, 8, 3}};
    fill(first, split[1], right);
    fill(second, split[0], left);
    // One cache that fills the second tile first: its ids are not the log's order.
    PathKeyCache backwards(kK);
    std::vector<PathLogTile> reversed{{0, 0, 4, 3}, {4, 0, 8, 3}};
    fill(backwards, reversed[1], right);
    fill(backwards, reversed[0], left);
    for (int threads : {1, 2, 3}) {
        expect_same(reference, assemble_log(window_info(), single, threads),
                    "one cache, threads " + std::to_string(threads));
        expect_same(reference, assemble_log(window_info(), reversed, threads),
                    "one cache, second tile first, threads " + std::to_string(threads));
        expect_same(reference, assemble_log(window_info(), split, threads),
                    "two caches, threads " + std::to_string(threads));
    }

    // What the log must hold: keys by first appearance over the tiles in order, and per pixel
    // the sums of its contributions by key, in increasing key id.
    std::map<std::string, std::uint32_t> ids;
    std::vector<std::map<std::uint32_t, float>> sums(24);
    std::vector<KindId> kinds;
    std::string bytes;
    for (const auto* tile : {&left, &right}) {
        for (const Contribution& c : *tile) {
            encode_signature_key(c.scattering.data(), c.scattering.size(), c.emitter, kK, kinds,
                                 bytes);
            const std::uint32_t id =
                ids.try_emplace(bytes, std::uint32_t(ids.size())).first->second;
            sums[std::size_t(c.y * 8 + c.x)][id] += c.value;
        }
    }
    ASSERT_EQ(reference.keys.size(), ids.size());
    for (const auto& [key, id] : ids) {
        EXPECT_EQ(encode_key(reference.keys[id]), key) << "key " << id;
    }
    for (std::size_t p = 0; p < sums.size(); ++p) {
        ASSERT_EQ(reference.offsets[p + 1] - reference.offsets[p], sums[p].size()) << "pixel " << p;
        std::uint64_t e = reference.offsets[p];
        for (const auto& [id, sum] : sums[p]) {
            EXPECT_EQ(reference.entry_keys[e], id) << "pixel " << p;
            EXPECT_FLOAT_EQ(reference.entry_values[e].r, sum) << "pixel " << p;
            ++e;
        }
    }
}

// A render stopped early (Ctrl-C) leaves tiles no cache began: they hold nothing, whether no
// tile was begun at all or some were.
TEST(PathLogAssembleTest, TilesNoCacheBeganAreEmptyPixels) {
    const std::vector<PathLogTile> none{{0, 0, 4, 3}, {4, 0, 8, 3}};
    for (int threads : {1, 2}) {
        const PathLog log = assemble_log(window_info(), none, threads);
        EXPECT_TRUE(log.keys.empty());
        EXPECT_EQ(log.offsets, std::vector<std::uint64_t>(25, 0));
        EXPECT_EQ(log.alpha, std::vector<float>(24, 0.0f));
    }

    std::mt19937 rng(5);
    const std::vector<Contribution> right = random_paths(rng, 4);
    PathKeyCache cache(kK);
    std::vector<PathLogTile> half{{0, 0, 4, 3}, {4, 0, 8, 3}};
    fill(cache, half[1], right);
    const PathLog log = assemble_log(window_info(), half, 2);
    std::size_t entries_right = 0;
    for (std::size_t p = 0; p < 24; ++p) {
        const std::uint64_t n = log.offsets[p + 1] - log.offsets[p];
        if (p % 8 < 4) {
            EXPECT_EQ(n, 0u) << "pixel " << p << " of the tile no cache began";
        }
        entries_right += n;
    }
    EXPECT_EQ(entries_right, half[1].entries.size());
    EXPECT_FALSE(log.keys.empty());
}

}  // namespace
}  // namespace lpe
