// Path-tracer samples and rays per second on the example scenes against raw Embree on the same
// BVH, with every rtcIntersect1 and rtcOccluded1 counted through the linker's --wrap.
#include "lpe/path_log.h"
#include "render/gltf_loader.h"
#include "render/math.h"
#include "render/ray_tracer.h"
#include "render/renderer.h"
#include "render/scene.h"

#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <x86intrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace {

using lpe::render::Vec3;

constexpr int kSamplesPerPixel = 4;
constexpr int kMaxDepth = 8;
constexpr std::size_t kRayBatch = std::size_t(1) << 16;  // random rays drawn once, reused
constexpr std::uint64_t kRaySeed = 0x5eed'0e3b'0000'0001;
constexpr float kInfinity = std::numeric_limits<float>::infinity();

// ---------------------------------------------------------------------------------------------
// Ray counting. The benchmark links with -Wl,--wrap=rtcIntersect1,--wrap=rtcOccluded1, so every
// call from the (static) librender lands in __wrap_* below, which counts it and calls Embree.
// Each thread has its own counters, so counting adds no shared cache line to the hot path.
// While g_time_calls is set, the wrappers also add up the TSC ticks spent inside Embree.

// One query as the renderer asked it, for replaying the renderer's own rays without the
// renderer (ray_rate_ratio's phase 5).
struct RecordedRay {
    Vec3 origin, direction;
    float t_min, t_max;
    bool occlusion;
};

struct alignas(64) ThreadRays {
    std::atomic<std::uint64_t> intersect{0};
    std::atomic<std::uint64_t> occluded{0};
    std::atomic<std::uint64_t> ticks{0};
    std::vector<RecordedRay> recorded;  ///< while g_record_rays is set, this thread's queries
};

std::atomic<bool> g_time_calls{false};
std::atomic<bool> g_record_rays{false};

std::mutex g_rays_mutex;
std::vector<std::unique_ptr<ThreadRays>> g_rays;  // one per thread that ever traced; never freed

ThreadRays& thread_rays() {
    thread_local ThreadRays* mine = [] {
        std::lock_guard<std::mutex> lock(g_rays_mutex);
        g_rays.push_back(std::make_unique<ThreadRays>());
        return g_rays.back().get();
    }();
    return *mine;
}

// Only the owning thread writes its counters: a relaxed load and store, no locked instruction.
void add(std::atomic<std::uint64_t>& counter, std::uint64_t n) {
    counter.store(counter.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
}

// Counts one call of `trace` in `counter` (and times it while g_time_calls is set).
template <typename Trace>
void counted(std::atomic<std::uint64_t> ThreadRays::*counter, Trace&& trace) {
    ThreadRays& mine = thread_rays();
    add(mine.*counter, 1);
    if (g_time_calls.load(std::memory_order_relaxed)) {
        const std::uint64_t start = __rdtsc();
        trace();
        add(mine.ticks, __rdtsc() - start);
    } else {
        trace();
    }
}

struct RayCount {
    std::uint64_t intersect = 0, occluded = 0, ticks = 0;
    std::uint64_t total() const { return intersect + occluded; }
    RayCount operator+(const RayCount& o) const {
        return {intersect + o.intersect, occluded + o.occluded, ticks + o.ticks};
    }
    RayCount operator-(const RayCount& o) const {
        return {intersect - o.intersect, occluded - o.occluded, ticks - o.ticks};
    }
};

// The rays traced so far by all threads (call it when no other thread is tracing).
RayCount rays_so_far() {
    std::lock_guard<std::mutex> lock(g_rays_mutex);
    RayCount sum;
    for (const std::unique_ptr<ThreadRays>& t : g_rays) {
        sum.intersect += t->intersect.load(std::memory_order_relaxed);
        sum.occluded += t->occluded.load(std::memory_order_relaxed);
        sum.ticks += t->ticks.load(std::memory_order_relaxed);
    }
    return sum;
}

}  // namespace

extern "C" {
void __real_rtcIntersect1(RTCScene scene, RTCIntersectContext* context, RTCRayHit* rayhit);
void __real_rtcOccluded1(RTCScene scene, RTCIntersectContext* context, RTCRay* ray);

void __wrap_rtcIntersect1(RTCScene scene, RTCIntersectContext* context, RTCRayHit* rayhit) {
    if (g_record_rays.load(std::memory_order_relaxed)) {
        const RTCRay& r = rayhit->ray;
        thread_rays().recorded.push_back(
            {{r.org_x, r.org_y, r.org_z}, {r.dir_x, r.dir_y, r.dir_z}, r.tnear, r.tfar, false});
    }
    counted(&ThreadRays::intersect, [&] { __real_rtcIntersect1(scene, context, rayhit); });
}

void __wrap_rtcOccluded1(RTCScene scene, RTCIntersectContext* context, RTCRay* ray) {
    if (g_record_rays.load(std::memory_order_relaxed)) {
        thread_rays().recorded.push_back({{ray->org_x, ray->org_y, ray->org_z},
                                          {ray->dir_x, ray->dir_y, ray->dir_z},
                                          ray->tnear,
                                          ray->tfar,
                                          true});
    }
    counted(&ThreadRays::occluded, [&] { __real_rtcOccluded1(scene, context, ray); });
}
}

namespace {

// ---------------------------------------------------------------------------------------------
// Scenes and random rays.

const lpe::render::Scene* example_scene(const std::string& name) {
    static std::mutex mutex;
    static std::map<std::string, std::unique_ptr<lpe::render::Scene>> scenes;
    std::lock_guard<std::mutex> lock(mutex);
    auto found = scenes.find(name);
    if (found == scenes.end()) {
        const std::string path =
            std::string(LPE_SOURCE_DIR) + "/examples/" + name + "/" + name + ".gltf";
        lpe::Expected<lpe::render::Scene> scene = lpe::render::load_gltf(path);
        if (!scene) {
            std::fprintf(stderr, "render_bench: cannot load %s: %s\n", path.c_str(),
                         scene.errors().front().message.c_str());
            return nullptr;
        }
        found = scenes.emplace(name, std::make_unique<lpe::render::Scene>(std::move(*scene))).first;
    }
    return found->second.get();
}

// splitmix64, so every platform draws the same rays.
class SplitMix {
public:
    explicit SplitMix(std::uint64_t seed) : m_state(seed) {}
    float uniform() {  // [0, 1)
        std::uint64_t z = (m_state += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return float((z ^ (z >> 31)) >> 40) * 0x1.0p-24f;
    }

private:
    std::uint64_t m_state;
};

// Incoherent rays in the scene's bounding box (for cornell: the room): origins uniform in the
// box, directions uniform on the sphere; occlusion rays are segments to a second such point.
struct RandomRays {
    std::vector<Vec3> origin, direction;  // closest-hit rays, t in (0, inf)
    std::vector<Vec3> segment_direction;  // occlusion rays from the same origins
    std::vector<float> segment_length;
};

RandomRays random_rays(const lpe::render::Scene& scene) {
    Vec3 lo{kInfinity, kInfinity, kInfinity}, hi = -lo;
    for (const lpe::render::Mesh& mesh : scene.meshes) {
        for (const Vec3& p : mesh.positions) {
            lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
            hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
        }
    }
    SplitMix rng(kRaySeed);
    auto point = [&] {
        return Vec3{lo.x + (hi.x - lo.x) * rng.uniform(), lo.y + (hi.y - lo.y) * rng.uniform(),
                    lo.z + (hi.z - lo.z) * rng.uniform()};
    };
    RandomRays rays;
    for (std::size_t i = 0; i < kRayBatch; ++i) {
        const Vec3 o = point();
        const float z = 1 - 2 * rng.uniform(), phi = 2 * lpe::render::kPi * rng.uniform();
        const float r = std::sqrt(std::max(0.0f, 1 - z * z));
        rays.origin.push_back(o);
        rays.direction.push_back({r * std::cos(phi), r * std::sin(phi), z});
        const Vec3 d = point() - o;
        rays.segment_length.push_back(lpe::render::length(d));
        rays.segment_direction.push_back(lpe::render::normalize(d));
    }
    return rays;
}

// A scene's BVH, built once by RayTracer::create as render() builds it, and its rays.
struct RawFixture {
    std::shared_ptr<lpe::render::RayTracer> tracer;
    RandomRays rays;
};

const RawFixture* raw_fixture(const std::string& name) {
    static std::mutex mutex;
    static std::map<std::string, std::unique_ptr<RawFixture>> fixtures;
    std::lock_guard<std::mutex> lock(mutex);
    auto found = fixtures.find(name);
    if (found != fixtures.end()) {
        return found->second.get();
    }
    const lpe::render::Scene* scene = example_scene(name);
    if (scene == nullptr) {
        return nullptr;
    }
    auto tracer = lpe::render::RayTracer::create(*scene, 1);
    if (!tracer) {
        std::fprintf(stderr, "render_bench: %s\n", tracer.errors().front().message.c_str());
        return nullptr;
    }
    auto f = std::make_unique<RawFixture>();
    f->tracer = *tracer;
    f->rays = random_rays(*scene);
    return fixtures.emplace(name, std::move(f)).first->second.get();
}

void flush_denormals() {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

// `count` closest-hit rays from the batch, starting at ray `first`; returns the hits.
std::uint64_t trace_intersect(const RawFixture& f, std::size_t first, std::uint64_t count) {
    std::uint64_t hits = 0;
    lpe::render::Hit hit;
    for (std::uint64_t i = 0; i < count; ++i) {
        const std::size_t r = (first + i) % kRayBatch;
        hits += f.tracer->intersect(f.rays.origin[r], f.rays.direction[r], 0, kInfinity, hit);
    }
    return hits;
}

// `count` occlusion segments from the batch, starting at ray `first`; returns the blocked ones.
std::uint64_t trace_occluded(const RawFixture& f, std::size_t first, std::uint64_t count) {
    std::uint64_t blocked = 0;
    for (std::uint64_t i = 0; i < count; ++i) {
        const std::size_t r = (first + i) % kRayBatch;
        blocked += f.tracer->occluded(f.rays.origin[r], f.rays.segment_direction[r], 0,
                                      f.rays.segment_length[r]);
    }
    return blocked;
}

// Every thread's recorded queries, taken out of the counters (call it when no thread traces).
std::vector<std::vector<RecordedRay>> take_recorded_rays() {
    std::lock_guard<std::mutex> lock(g_rays_mutex);
    std::vector<std::vector<RecordedRay>> lists;
    for (const std::unique_ptr<ThreadRays>& t : g_rays) {
        if (!t->recorded.empty()) {
            lists.push_back(std::move(t->recorded));
            t->recorded.clear();
        }
    }
    return lists;
}

// Traces recorded queries in their order; returns the hits and blocked segments.
std::uint64_t replay(const RawFixture& f, const std::vector<RecordedRay>& rays) {
    flush_denormals();
    std::uint64_t found = 0;
    lpe::render::Hit hit;
    for (const RecordedRay& r : rays) {
        found += r.occlusion ? f.tracer->occluded(r.origin, r.direction, r.t_min, r.t_max)
                             : f.tracer->intersect(r.origin, r.direction, r.t_min, r.t_max, hit);
    }
    return found;
}

lpe::render::RenderSettings settings_for(int size, int threads) {
    lpe::render::RenderSettings s;
    s.width = s.height = size;
    s.sample_begin = 0;
    s.sample_end = kSamplesPerPixel;
    s.max_depth = kMaxDepth;
    s.integrator = lpe::render::IntegratorKind::Mis;
    s.threads = threads;
    return s;
}

int thread_count(int threads) {
    return threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
}

// CPU seconds of this process (CLOCK_PROCESS_CPUTIME_ID) or thread (CLOCK_THREAD_CPUTIME_ID):
// unlike wall time, not inflated when other work on the machine takes the cores.
double cpu_seconds(clockid_t clock) {
    timespec ts{};
    clock_gettime(clock, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// ---------------------------------------------------------------------------------------------
// Benchmarks.

// render(): 4 spp, max depth 8, mis, no AOVs, the whole frame (BVH build and setup included).
// items_per_second is samples per second; rays are counted exactly.
void bm_render(benchmark::State& state, const std::string& name, int size, int threads) {
    const lpe::render::Scene* scene = example_scene(name);
    if (scene == nullptr) {
        state.SkipWithError("cannot load the scene");
        return;
    }
    const lpe::render::RenderSettings settings = settings_for(size, threads);
    RayCount rays;
    std::uint64_t reported = 0;  // the renderer's own count, RenderedFrame::rays
    double cpu = 0;
    for (auto _ : state) {
        const RayCount before = rays_so_far();
        const double cpu0 = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID);
        lpe::Expected<lpe::render::RenderedFrame> frame =
            lpe::render::render(*scene, settings, {}, {});
        cpu += cpu_seconds(CLOCK_PROCESS_CPUTIME_ID) - cpu0;
        rays = rays + (rays_so_far() - before);
        if (!frame) {
            state.SkipWithError(frame.errors().front().message.c_str());
            return;
        }
        benchmark::DoNotOptimize(frame->beauty.data());
        reported += frame->rays;
    }
    const double samples = double(state.iterations()) * size * size * kSamplesPerPixel;
    if (rays.total() == 0) {
        state.SkipWithError("no rays counted: is librender a static library linked with --wrap?");
        return;
    }
    state.SetItemsProcessed(std::int64_t(samples));
    state.counters["rays_per_second"] =
        benchmark::Counter(double(rays.total()), benchmark::Counter::kIsRate);
    state.counters["rays_per_sample"] = double(rays.total()) / samples;
    state.counters["shadow_share"] = double(rays.occluded) / double(rays.total());
    state.counters["threads"] = thread_count(threads);
    // Per CPU-second of the whole process (all render threads): the load-independent figures.
    state.counters["samples_per_cpu_second"] = samples / cpu;
    state.counters["rays_per_cpu_second"] = double(rays.total()) / cpu;
    state.counters["renderer_counter_match"] = reported == rays.total() ? 1 : 0;
}

// render() of a 1x1 frame with 1 sample: the per-call setup (BVH build, event table, light
// sampler, albedo tables) that bm_render also pays.
void bm_render_setup(benchmark::State& state, const std::string& name) {
    const lpe::render::Scene* scene = example_scene(name);
    if (scene == nullptr) {
        state.SkipWithError("cannot load the scene");
        return;
    }
    lpe::render::RenderSettings settings = settings_for(1, 1);
    settings.sample_end = 1;
    for (auto _ : state) {
        lpe::Expected<lpe::render::RenderedFrame> frame =
            lpe::render::render(*scene, settings, {}, {});
        benchmark::DoNotOptimize(frame.has_value());
    }
}

// Raw RayTracer::intersect (rtcIntersect1) on the cornell BVH, incoherent rays; per thread.
void bm_embree_intersect(benchmark::State& state) {
    const RawFixture* f = raw_fixture("cornell");
    if (f == nullptr) {
        state.SkipWithError("cannot build the cornell BVH");
        return;
    }
    flush_denormals();
    std::uint64_t hits = 0;
    const double cpu0 = cpu_seconds(CLOCK_THREAD_CPUTIME_ID);
    for (auto _ : state) {
        hits += trace_intersect(*f, std::size_t(state.thread_index()) * 7919, kRayBatch);
    }
    const double cpu = cpu_seconds(CLOCK_THREAD_CPUTIME_ID) - cpu0;
    state.SetItemsProcessed(std::int64_t(state.iterations() * kRayBatch));
    state.counters["rays_per_thread_cpu_second"] = benchmark::Counter(
        double(state.iterations() * kRayBatch) / cpu, benchmark::Counter::kAvgThreads);
    state.counters["hit_fraction"] = benchmark::Counter(
        double(hits) / double(state.iterations() * kRayBatch), benchmark::Counter::kAvgThreads);
}

// Raw RayTracer::occluded (rtcOccluded1): segments between two random points of the room.
void bm_embree_occluded(benchmark::State& state) {
    const RawFixture* f = raw_fixture("cornell");
    if (f == nullptr) {
        state.SkipWithError("cannot build the cornell BVH");
        return;
    }
    flush_denormals();
    std::uint64_t blocked = 0;
    const double cpu0 = cpu_seconds(CLOCK_THREAD_CPUTIME_ID);
    for (auto _ : state) {
        blocked += trace_occluded(*f, std::size_t(state.thread_index()) * 7919, kRayBatch);
    }
    const double cpu = cpu_seconds(CLOCK_THREAD_CPUTIME_ID) - cpu0;
    state.SetItemsProcessed(std::int64_t(state.iterations() * kRayBatch));
    state.counters["rays_per_thread_cpu_second"] = benchmark::Counter(
        double(state.iterations() * kRayBatch) / cpu, benchmark::Counter::kAvgThreads);
    state.counters["blocked_fraction"] = benchmark::Counter(
        double(blocked) / double(state.iterations() * kRayBatch), benchmark::Counter::kAvgThreads);
}

// Wall and process-CPU seconds of one phase of bm_ray_rate_ratio.
struct PhaseTime {
    double wall = 0, cpu = 0;
    PhaseTime& operator+=(const PhaseTime& o) {
        wall += o.wall;
        cpu += o.cpu;
        return *this;
    }
};

// Runs `phase` and returns how long it took.
template <typename Phase>
PhaseTime timed(Phase&& phase) {
    using Clock = std::chrono::steady_clock;
    const double cpu0 = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID);
    const Clock::time_point t0 = Clock::now();
    phase();
    const Clock::time_point t1 = Clock::now();
    return {std::chrono::duration<double>(t1 - t0).count(),
            cpu_seconds(CLOCK_PROCESS_CPUTIME_ID) - cpu0};
}

// The ray-rate ratio, measured back to back in each iteration on a scene at 256x256 (mis, 4 spp,
// depth 8), all phases with the same thread count:
//   1. render() of a 1x1 frame with 1 sample: the per-call setup;
//   2. render() of the frame, counting its closest-hit and occlusion rays exactly;
//   3. the same numbers of incoherent closest-hit and occlusion rays, raw, on the same BVH;
//   4. render() again with the wrappers timing every Embree call (TSC), for Embree's share;
//   5. render() once more with the wrappers recording every query, then those queries replayed
//      in the same order on the same BVH, each thread its own: the renderer's rays without the
//      renderer.
// ratio = time 3 / time 2 = renderer rays/s : raw rays/s for the renderer's own mix of the two
// kinds; ratio_cpu the same in process CPU time; ratio_own_rays_cpu = CPU time 5 / CPU time 2.
// The reported time is phase 2's (wall).
void bm_ray_rate_ratio(benchmark::State& state, const std::string& name, int threads) {
    const lpe::render::Scene* scene = example_scene(name);
    const RawFixture* f = raw_fixture(name);
    if (scene == nullptr || f == nullptr) {
        state.SkipWithError(("cannot load the " + name + " scene").c_str());
        return;
    }
    const int n = thread_count(threads);
    const lpe::render::RenderSettings settings = settings_for(256, threads);
    lpe::render::RenderSettings setup_settings = settings_for(1, threads);
    setup_settings.sample_end = 1;
    PhaseTime setup, render, raw, timed_render, own_rays;
    double embree_s = 0;
    RayCount rays;
    for (auto _ : state) {
        // 1.
        setup += timed([&] {
            auto frame = lpe::render::render(*scene, setup_settings, {}, {});
            benchmark::DoNotOptimize(frame.has_value());
        });

        // 2.
        const RayCount before = rays_so_far();
        bool ok = false;
        const PhaseTime render_time = timed([&] {
            auto frame = lpe::render::render(*scene, settings, {}, {});
            ok = bool(frame);
            benchmark::DoNotOptimize(frame.has_value());
        });
        const RayCount traced = rays_so_far() - before;
        if (!ok || traced.total() == 0) {
            state.SkipWithError("render failed or no rays counted (is librender linked --wrap?)");
            return;
        }
        render += render_time;

        // 3. The same rays' worth of raw work, split evenly over n threads (the calling thread
        // alone for n = 1).
        std::atomic<std::uint64_t> sink{0};
        auto share = [&](int t) {
            flush_denormals();
            const std::uint64_t ni = traced.intersect / n + (t == 0 ? traced.intersect % n : 0);
            const std::uint64_t no = traced.occluded / n + (t == 0 ? traced.occluded % n : 0);
            const std::size_t first = std::size_t(t) * (kRayBatch / 2);
            sink += trace_intersect(*f, first, ni) + trace_occluded(*f, first, no);
        };
        raw += timed([&] {
            std::vector<std::thread> workers;
            for (int t = 1; t < n; ++t) {
                workers.emplace_back(share, t);
            }
            share(0);
            for (std::thread& w : workers) {
                w.join();
            }
        });
        benchmark::DoNotOptimize(sink.load());

        // 4.
        g_time_calls = true;
        const RayCount timed_before = rays_so_far();
        std::uint64_t c0 = 0, c1 = 0;
        const PhaseTime t4 = timed([&] {
            c0 = __rdtsc();
            auto frame = lpe::render::render(*scene, settings, {}, {});
            c1 = __rdtsc();
            benchmark::DoNotOptimize(frame.has_value());
        });
        g_time_calls = false;
        timed_render += t4;
        embree_s += double((rays_so_far() - timed_before).ticks) * t4.wall / double(c1 - c0);

        // 5. A render that records its rays (not timed: recording costs), then the rays alone,
        // each thread's list on a thread of its own (all lists on the calling thread for n = 1).
        g_record_rays = true;
        benchmark::DoNotOptimize(lpe::render::render(*scene, settings, {}, {}).has_value());
        g_record_rays = false;
        std::vector<std::vector<RecordedRay>> lists = take_recorded_rays();
        own_rays += timed([&] {
            std::vector<std::thread> workers;
            for (std::size_t t = 1; t < lists.size() && n > 1; ++t) {
                workers.emplace_back([&, t] { sink += replay(*f, lists[t]); });
            }
            for (std::size_t t = 0; t < lists.size(); ++t) {
                if (t == 0 || n == 1) {
                    sink += replay(*f, lists[t]);
                }
            }
            for (std::thread& w : workers) {
                w.join();
            }
        });
        benchmark::DoNotOptimize(sink.load());

        state.SetIterationTime(render_time.wall);
        rays = rays + traced;
    }
    const double total = double(rays.total());
    state.counters["renderer_rays_per_second"] = total / render.wall;
    state.counters["raw_rays_per_second"] = total / raw.wall;
    state.counters["ratio"] = raw.wall / render.wall;
    state.counters["ratio_cpu"] = raw.cpu / render.cpu;
    state.counters["ratio_cpu_without_setup"] = raw.cpu / (render.cpu - setup.cpu);
    state.counters["ratio_own_rays_cpu"] = own_rays.cpu / render.cpu;
    state.counters["setup_share"] = setup.wall / render.wall;
    // Time inside rtcIntersect1/rtcOccluded1 (TSC, so wall time) over the timed render's wall
    // time times n threads: how much of the renderer's work is tracing its own rays. Time the
    // threads lose to other processes inflates both sides alike; still the noisiest counter.
    state.counters["embree_share"] = embree_s / (timed_render.wall * n);
    state.counters["rays_per_sample"] =
        total / (double(state.iterations()) * 256 * 256 * kSamplesPerPixel);
    state.counters["shadow_share"] = double(rays.occluded) / total;
    state.counters["threads"] = n;
}

// What the path log costs, measured back to back in each iteration on cornell at 128x128, 64 spp
// (mis, depth 8, K = 6, lpe-render's defaults), all phases with the same thread count:
//   1. render() without a log;
//   2. render() with a log (recording the contributions and assembling the tiles);
//   3. write_path_log() of that log to a temporary file (serializing and compressing it).
// recording_overhead = (2 - 1) / 1, write_overhead = 3 / 1, log_overhead = (2 + 3 - 1) / 1, each
// in process CPU time (_cpu) and wall time. The reported time is phase 1's (wall).
void bm_log_overhead(benchmark::State& state, int threads) {
    const lpe::render::Scene* scene = example_scene("cornell");
    if (scene == nullptr) {
        state.SkipWithError("cannot load the cornell scene");
        return;
    }
    lpe::render::RenderSettings settings = settings_for(128, threads);
    settings.sample_end = 64;
    lpe::render::RenderSettings logged = settings;
    logged.log_prefix_length = 6;
    const std::filesystem::path file =
        std::filesystem::temp_directory_path()
        / ("render_bench_log_" + std::to_string(std::uintptr_t(&state)) + ".lpl");
    PhaseTime plain, with_log, write;
    double bytes = 0;
    for (auto _ : state) {
        // 1.
        const PhaseTime plain_time = timed([&] {
            auto frame = lpe::render::render(*scene, settings, {}, {});
            benchmark::DoNotOptimize(frame.has_value());
        });
        plain += plain_time;

        // 2.
        std::optional<lpe::Expected<lpe::render::RenderedFrame>> frame;
        with_log += timed([&] { frame.emplace(lpe::render::render(*scene, logged, {}, {})); });
        if (!*frame || !(*frame)->has_log) {
            state.SkipWithError("render with a log failed");
            return;
        }

        // 3.
        bool written = false;
        write += timed(
            [&] { written = lpe::write_path_log((*frame)->log, file.string(), threads).empty(); });
        if (!written) {
            state.SkipWithError("cannot write the log to the temporary directory");
            return;
        }
        bytes += double(std::filesystem::file_size(file));
        state.SetIterationTime(plain_time.wall);
    }
    std::error_code ignored;
    std::filesystem::remove(file, ignored);
    state.counters["recording_overhead_cpu"] = (with_log.cpu - plain.cpu) / plain.cpu;
    state.counters["write_overhead_cpu"] = write.cpu / plain.cpu;
    state.counters["log_overhead_cpu"] = (with_log.cpu + write.cpu - plain.cpu) / plain.cpu;
    state.counters["recording_overhead"] = (with_log.wall - plain.wall) / plain.wall;
    state.counters["write_overhead"] = write.wall / plain.wall;
    state.counters["log_overhead"] = (with_log.wall + write.wall - plain.wall) / plain.wall;
    state.counters["log_bytes_per_pixel"] = bytes / (double(state.iterations()) * 128 * 128);
    state.counters["threads"] = thread_count(threads);
}

void register_benchmarks() {
    for (const char* name : {"cornell", "mirror"}) {
        for (int size : {256, 512}) {
            for (int threads : {1, 0}) {
                const std::string label = std::string("render/") + name + "/" + std::to_string(size)
                                          + (threads == 1 ? "/threads:1" : "/threads:all");
                benchmark::RegisterBenchmark(label.c_str(), bm_render, name, size, threads)
                    ->Unit(benchmark::kMillisecond)
                    ->UseRealTime();
            }
        }
        benchmark::RegisterBenchmark((std::string("render_setup/") + name).c_str(), bm_render_setup,
                                     name)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
    }
    for (int threads : {1, 2}) {
        benchmark::RegisterBenchmark("embree/cornell/intersect1", bm_embree_intersect)
            ->Threads(threads)
            ->UseRealTime();
        benchmark::RegisterBenchmark("embree/cornell/occluded1", bm_embree_occluded)
            ->Threads(threads)
            ->UseRealTime();
    }
    // cornell, a closed room, is the reference; the gallery (2,172 triangles under an
    // environment) is open, so many of its rays, the renderer's and the random ones, leave it.
    for (const char* name : {"cornell", "gallery"}) {
        for (int threads : {1, 0}) {
            const std::string label = std::string("ray_rate_ratio/") + name + "/256"
                                      + (threads == 1 ? "/threads:1" : "/threads:all");
            benchmark::RegisterBenchmark(label.c_str(), bm_ray_rate_ratio, name, threads)
                ->Unit(benchmark::kMillisecond)
                ->UseManualTime()
                ->Iterations(1);
        }
    }
    for (int threads : {1, 0}) {
        benchmark::RegisterBenchmark(threads == 1 ? "log_overhead/cornell/128/threads:1"
                                                  : "log_overhead/cornell/128/threads:all",
                                     bm_log_overhead, threads)
            ->Unit(benchmark::kMillisecond)
            ->UseManualTime()
            ->Iterations(1);
    }
}

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
        return 1;
    }
    register_benchmarks();
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
