// One-pass evaluation of many expressions over a trie of a million signatures, against a plain
// walk of the same trie that does no matching.
#include "lpe/alphabet.h"
#include "lpe/automaton.h"
#include "lpe/check.h"
#include "lpe/presets.h"
#include "lpe/trie.h"

#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>
#include <vector>

namespace {

constexpr std::size_t kSignatureCount = 1'000'000;
constexpr std::size_t kMinLength = 2;
constexpr std::size_t kMaxLength = 10;
constexpr std::uint64_t kSeed = 0x5eed'1e7b'0000'0001;

// splitmix64: a fixed generator, so every platform builds the same trie (std distributions
// are implementation-defined).
class Rng {
public:
    explicit Rng(std::uint64_t seed) : m_state(seed) {}
    std::uint64_t next() {
        std::uint64_t z = (m_state += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    /// Uniform in [0, n) (the modulo bias is negligible for small n).
    std::size_t below(std::size_t n) { return std::size_t(next() % n); }

private:
    std::uint64_t m_state;
};

// One vertex kind of the scene and how often paths pick it, relative to its group.
struct WeightedKind {
    lpe::VertexKindTable::KindId id;
    unsigned weight;
};

// A scene's vertex kinds, grouped by where a well-formed signature may use them.
struct Scene {
    lpe::VertexKindTable kinds;
    lpe::VertexKindTable::KindId camera = 0;
    std::vector<WeightedKind> scattering;  // R and T: the middle of a path
    std::vector<WeightedKind> emitters;    // L, O and B: the last vertex
};

lpe::Vertex vertex(lpe::EventType event,
                   lpe::Scatter scatter,
                   std::string object = {},
                   std::string material = {},
                   lpe::Lobe lobe = lpe::Lobe::None,
                   bool delta = false) {
    lpe::Vertex v;
    v.event = event;
    v.scatter = scatter;
    v.object_label = std::move(object);
    v.material_label = std::move(material);
    v.lobe = lobe;
    v.delta_light = delta;
    return v;
}

// 40 kinds as a small production scene has them: objects '1', '2' and 'cube', material '1',
// coat and sheen lobes on glossy reflection, two area lights and two delta lights, an emissive
// object and the environment. Diffuse reflection is the most common event, as in most renders.
Scene make_scene() {
    using lpe::EventType;
    using lpe::Lobe;
    using lpe::Scatter;
    Scene scene;
    auto add = [&](std::vector<WeightedKind>* group, const lpe::Vertex& v, unsigned weight) {
        const lpe::VertexKindTable::KindId id = *scene.kinds.intern(v);
        if (group != nullptr) {
            group->push_back({id, weight});
        }
        return id;
    };
    scene.camera = add(nullptr, vertex(EventType::Camera, Scatter::None), 0);

    std::vector<WeightedKind>* mid = &scene.scattering;
    const EventType r = EventType::Reflection;
    const EventType t = EventType::Transmission;
    add(mid, vertex(r, Scatter::Diffuse), 30);
    add(mid, vertex(r, Scatter::Diffuse, "1"), 12);
    add(mid, vertex(r, Scatter::Diffuse, "2"), 12);
    add(mid, vertex(r, Scatter::Diffuse, "cube"), 8);
    add(mid, vertex(r, Scatter::Diffuse, "", "1"), 8);
    add(mid, vertex(r, Scatter::Diffuse, "cube", "1"), 6);
    add(mid, vertex(r, Scatter::Diffuse, "1", "1"), 4);
    add(mid, vertex(r, Scatter::Glossy), 10);
    add(mid, vertex(r, Scatter::Glossy, "1"), 5);
    add(mid, vertex(r, Scatter::Glossy, "2"), 5);
    add(mid, vertex(r, Scatter::Glossy, "cube"), 4);
    add(mid, vertex(r, Scatter::Glossy, "", "1"), 4);
    add(mid, vertex(r, Scatter::Glossy, "", "", Lobe::Coat), 6);
    add(mid, vertex(r, Scatter::Glossy, "", "", Lobe::Sheen), 3);
    add(mid, vertex(r, Scatter::Glossy, "", "1", Lobe::Coat), 4);
    add(mid, vertex(r, Scatter::Glossy, "cube", "1", Lobe::Coat), 3);
    add(mid, vertex(r, Scatter::Glossy, "2", "", Lobe::Sheen), 2);
    add(mid, vertex(r, Scatter::Singular), 6);
    add(mid, vertex(r, Scatter::Singular, "1"), 3);
    add(mid, vertex(r, Scatter::Singular, "cube"), 3);
    add(mid, vertex(r, Scatter::Singular, "", "1"), 2);
    add(mid, vertex(t, Scatter::Diffuse), 3);
    add(mid, vertex(t, Scatter::Diffuse, "cube"), 2);
    add(mid, vertex(t, Scatter::Diffuse, "", "1"), 2);
    add(mid, vertex(t, Scatter::Glossy), 3);
    add(mid, vertex(t, Scatter::Glossy, "2"), 2);
    add(mid, vertex(t, Scatter::Glossy, "", "1"), 2);
    add(mid, vertex(t, Scatter::Singular), 5);
    add(mid, vertex(t, Scatter::Singular, "1"), 2);
    add(mid, vertex(t, Scatter::Singular, "cube"), 2);
    add(mid, vertex(t, Scatter::Singular, "", "1"), 2);

    std::vector<WeightedKind>* end = &scene.emitters;
    add(end, vertex(EventType::Light, Scatter::None), 10);
    add(end, vertex(EventType::Light, Scatter::None, "key"), 20);
    add(end, vertex(EventType::Light, Scatter::None, "fill"), 10);
    add(end, vertex(EventType::Light, Scatter::None, "rim", "", Lobe::None, true), 8);
    add(end, vertex(EventType::Light, Scatter::None, "sun", "", Lobe::None, true), 12);
    add(end, vertex(EventType::Object, Scatter::None), 4);
    add(end, vertex(EventType::Object, Scatter::None, "cube"), 4);
    add(end, vertex(EventType::Background, Scatter::None), 12);
    return scene;
}

lpe::VertexKindTable::KindId pick(Rng& rng, const std::vector<WeightedKind>& group) {
    unsigned total = 0;
    for (const WeightedKind& k : group) {
        total += k.weight;
    }
    std::size_t x = rng.below(total);
    for (const WeightedKind& k : group) {
        if (x < k.weight) {
            return k.id;
        }
        x -= k.weight;
    }
    return group.back().id;
}

// The scene, its trie of kSignatureCount distinct well-formed signatures (C, 0 to 8 R/T
// vertices, one emitter; lengths uniform in 2..10), and the presets the benchmarks bind.
struct Fixture {
    Scene scene;
    lpe::SignatureTrie trie;
    std::size_t draws = 0;
    std::vector<lpe::KindDfa> dfas;  // kEvaluatedPresets, bound to the scene's kinds
};

// 20 distinct preset expressions: render elements, light selects, boolean ones and labels.
// The one-expression benchmark takes the first.
constexpr const char* kEvaluatedPresets[] = {
    "gi",
    "beauty",
    "self_illumination",
    "background",
    "lighting",
    "specular",
    "sss",
    "reflection",
    "refraction",
    "direct_illumination",
    "full",
    "indirect",
    "gi_emissive",
    "gi_environment",
    "gi_minus_env",
    "emissive_and_gi",
    "lighting_through_refraction",
    "sss_behind_specular",
    "coat",
    "beauty_no_coat",
};

const Fixture& fixture() {
    static const Fixture kFixture = [] {
        Fixture f;
        f.scene = make_scene();
        Rng rng(kSeed);
        std::vector<lpe::VertexKindTable::KindId> signature;
        std::size_t distinct = 0;
        while (distinct < kSignatureCount) {
            const std::size_t length = kMinLength + rng.below(kMaxLength - kMinLength + 1);
            signature.clear();
            signature.push_back(f.scene.camera);
            while (signature.size() + 1 < length) {
                signature.push_back(pick(rng, f.scene.scattering));
            }
            signature.push_back(pick(rng, f.scene.emitters));
            // Emitters end every signature, so none is a prefix of another: a signature is new
            // exactly when its last node is.
            const lpe::SignatureTrie::NodeId parent =
                f.trie.insert(signature.data(), signature.size() - 1);
            const std::size_t middle = f.trie.size();
            f.trie.child(parent, signature.back());
            distinct += f.trie.size() > middle ? 1 : 0;
            ++f.draws;
        }
        for (const char* name : kEvaluatedPresets) {
            const lpe::Preset* preset = lpe::find_preset(name);
            LPE_CHECK(preset != nullptr);
            lpe::Expected<lpe::CompiledExpression> compiled =
                lpe::CompiledExpression::compile(preset->expression);
            LPE_CHECK(compiled.has_value());
            f.dfas.push_back(compiled->bind(f.scene.kinds));
        }
        return f;
    }();
    return kFixture;
}

void set_counters(benchmark::State& state, const Fixture& f) {
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(f.trie.size()));
    state.counters["nodes"] = double(f.trie.size());
    state.counters["signatures"] = double(kSignatureCount);
    state.counters["kinds"] = double(f.scene.kinds.size());
    state.counters["draws"] = double(f.draws);
}

// lpe::evaluate over the whole trie with the first range(0) expressions of kEvaluatedPresets.
void bm_evaluate(benchmark::State& state) {
    const Fixture& f = fixture();
    std::vector<const lpe::KindDfa*> dfas;
    for (std::int64_t i = 0; i < state.range(0); ++i) {
        dfas.push_back(&f.dfas[std::size_t(i)]);
    }
    for (auto _ : state) {
        std::vector<std::uint8_t> accepted = lpe::evaluate(f.trie, dfas);
        benchmark::DoNotOptimize(accepted.data());
        benchmark::ClobberMemory();
    }
    set_counters(state, f);
    state.counters["expressions"] = double(dfas.size());
}

// The baseline: the same parent-before-child pass with no automaton. Each of range(0) slots per
// node holds its parent's slot plus the node's kind id (the sum of the kind ids along the
// signature), and a byte per slot records its low bit. With range(0) = 20 it allocates, reads
// and writes exactly what evaluate() does for 20 expressions; only the table lookups are gone.
void bm_walk(benchmark::State& state) {
    const Fixture& f = fixture();
    const std::size_t e = std::size_t(state.range(0));
    const std::size_t n = f.trie.size();
    for (auto _ : state) {
        std::vector<std::uint32_t> sum(n * e);
        std::vector<std::uint8_t> low_bit(n * e);
        for (std::size_t node = 1; node < n; ++node) {
            const std::size_t parent = f.trie.parent(lpe::SignatureTrie::NodeId(node));
            const std::uint32_t kind = f.trie.kind(lpe::SignatureTrie::NodeId(node));
            for (std::size_t j = 0; j < e; ++j) {
                const std::uint32_t s = sum[parent * e + j] + kind;
                sum[node * e + j] = s;
                low_bit[node * e + j] = std::uint8_t(s & 1u);
            }
        }
        benchmark::DoNotOptimize(sum.data());
        benchmark::DoNotOptimize(low_bit.data());
        benchmark::ClobberMemory();
    }
    set_counters(state, f);
    state.counters["slots"] = double(e);
}

// What both passes pay before touching the trie: allocating and zeroing range(0) state slots
// (4 bytes) and range(0) result bytes per node, as evaluate() does.
void bm_allocate(benchmark::State& state) {
    const Fixture& f = fixture();
    const std::size_t e = std::size_t(state.range(0));
    const std::size_t n = f.trie.size();
    for (auto _ : state) {
        std::vector<std::uint32_t> sum(n * e);
        std::vector<std::uint8_t> low_bit(n * e);
        benchmark::DoNotOptimize(sum.data());
        benchmark::DoNotOptimize(low_bit.data());
        benchmark::ClobberMemory();
    }
    set_counters(state, f);
    state.counters["slots"] = double(e);
}

}  // namespace

BENCHMARK(bm_evaluate)->Arg(1)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK(bm_walk)->Arg(1)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK(bm_allocate)->Arg(1)->Arg(20)->Unit(benchmark::kMillisecond);
