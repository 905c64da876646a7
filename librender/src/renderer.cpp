// Tiles, threads, progress and cancellation around trace_sample.
#include "render/renderer.h"

#include "lpe/analysis.h"
#include "render/events.h"
#include "render/lights.h"
#include "render/ray_tracer.h"

#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <xmmintrin.h>

namespace lpe::render {

namespace {

constexpr int kTileSize = 16;

// Warnings for AOVs that no path of this scene can match (a typo in a label, say).
std::vector<std::string> check_aovs(const std::vector<AovRequest>& aovs, const EventTable& events) {
    std::vector<std::string> warnings;
    std::vector<const Node*> trees;
    for (const AovRequest& aov : aovs) {
        trees.push_back(&aov.expression.expression().root);
    }
    Expected<Analyzer> analyzer = Analyzer::create(trees, events.kinds());
    if (!analyzer) {
        return warnings;
    }
    for (std::size_t i = 0; i < aovs.size(); ++i) {
        if (analyzer->language(i).empty()) {
            warnings.push_back("AOV '" + aovs[i].name + "' ("
                               + aovs[i].expression.expression().source
                               + ") matches no light path this scene can produce");
        }
    }
    return warnings;
}

}  // namespace

Expected<RenderedFrame> render(const Scene& scene,
                               const RenderSettings& settings,
                               const std::vector<AovRequest>& aovs,
                               const Progress& progress) {
    if (settings.roulette_start < 1) {
        return Diagnostic{Severity::Error,
                          ErrorKind::BadSetting,
                          "Russian roulette's start must be a scattering vertex, 1 or more; got "
                              + std::to_string(settings.roulette_start),
                          {},
                          {}};
    }
    Expected<std::shared_ptr<RayTracer>> tracer = RayTracer::create(scene, settings.threads);
    if (!tracer) {
        return tracer.errors();
    }
    const ShadingTriangles triangles(scene);
    const EventTable events(scene);
    const LightSampler lights(scene, events);
    std::vector<AlbedoTables> albedo;
    std::vector<BsdfConstants> bsdf_constants;
    for (const Material& m : scene.materials) {
        albedo.push_back(AlbedoTables::compute(m));
        bsdf_constants.push_back(BsdfConstants::compute(m, &albedo.back()));
    }
    std::vector<BoundAov> bound;
    for (const AovRequest& aov : aovs) {
        bound.push_back(
            {aov.name, aov.expression.expression().source, aov.expression.bind(events.kinds())});
    }

    RenderContext context;
    context.scene = &scene;
    context.triangles = &triangles;
    context.tracer = tracer->get();
    context.events = &events;
    context.lights = &lights;
    context.albedo = &albedo;
    context.bsdf_constants = &bsdf_constants;
    context.aovs = &bound;
    context.integrator = settings.integrator;
    context.max_depth = settings.max_depth;
    context.roulette_start = settings.roulette_start;
    context.width = settings.width;
    context.height = settings.height;
    context.set_camera(scene.camera);

    RenderedFrame frame;
    frame.width = settings.width;
    frame.height = settings.height;
    frame.window =
        settings.crop.empty() ? Crop{0, 0, settings.width, settings.height} : settings.crop;
    frame.samples = settings.sample_end - settings.sample_begin;
    const std::size_t pixels = std::size_t(settings.width) * std::size_t(settings.height);
    frame.beauty.assign(pixels, Rgb{});
    frame.beauty_squares.assign(pixels, Rgb{});
    frame.alpha.assign(pixels, 0.0f);
    frame.done.assign(pixels, 0);
    frame.depth.assign(pixels, 0.0f);
    frame.normal.assign(pixels, Vec3{});
    frame.albedo.assign(pixels, Rgb{});
    for (const BoundAov& aov : bound) {
        frame.aov_names.push_back(aov.name);
        frame.aov_expressions.push_back(aov.expression);
        frame.aovs.emplace_back(pixels, Rgb{});
        frame.aov_squares.emplace_back(pixels, Rgb{});
    }
    frame.warnings = check_aovs(aovs, events);

    // Tiles of the window, in row order; each pixel belongs to exactly one tile.
    const Crop w = frame.window;
    const int tiles_x = (w.x1 - w.x0 + kTileSize - 1) / kTileSize;
    const int tiles_y = (w.y1 - w.y0 + kTileSize - 1) / kTileSize;
    const std::int64_t total = std::int64_t(w.x1 - w.x0) * (w.y1 - w.y0) * frame.samples;
    std::atomic<std::int64_t> done{0};
    std::atomic<std::uint64_t> invalid{0};
    std::atomic<std::uint64_t> rays{0};
    std::atomic<bool> cancelled{false};
    // One log builder per tile, assembled in tile order afterwards.
    const bool logging = settings.log_prefix_length >= 0;
    std::vector<PathLogTile> log_tiles;
    if (logging) {
        for (int t = 0; t < tiles_x * tiles_y; ++t) {
            const int tx0 = w.x0 + (t % tiles_x) * kTileSize,
                      ty0 = w.y0 + (t / tiles_x) * kTileSize;
            log_tiles.emplace_back(tx0, ty0, std::min(tx0 + kTileSize, w.x1),
                                   std::min(ty0 + kTileSize, w.y1));
        }
    }
    // What a thread learns of the keys in one tile serves it in the next.
    tbb::enumerable_thread_specific<PathKeyCache> key_caches(settings.log_prefix_length);

    auto render_tile = [&](int tile) {
        if (progress.cancel != nullptr && progress.cancel->load()) {
            cancelled = true;
            return;
        }
        // Denormals flushed to zero: Embree asks for it, and it keeps shading fast.
        _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
        _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
        const int tx = tile % tiles_x, ty = tile / tiles_x;
        const int x0 = w.x0 + tx * kTileSize, y0 = w.y0 + ty * kTileSize;
        const int x1 = std::min(x0 + kTileSize, w.x1), y1 = std::min(y0 + kTileSize, w.y1);
        SampleResult sample;
        SampleScratch scratch;
        PathLogTile* log_tile = logging ? &log_tiles[std::size_t(tile)] : nullptr;
        if (log_tile != nullptr) {
            sample.log = &key_caches.local();
            sample.log->begin(*log_tile);
        }
        std::uint64_t tile_invalid = 0;
        std::uint64_t tile_rays = 0;
        for (int y = y0; y < y1; ++y) {
            for (int x = x0; x < x1; ++x) {
                const std::size_t p = std::size_t(y) * std::size_t(settings.width) + std::size_t(x);
                for (int s = settings.sample_begin; s < settings.sample_end; ++s) {
                    Sampler sampler(settings.sampler, settings.seed, p, std::uint64_t(s));
                    sample.log_x = x;
                    sample.log_y = y;
                    trace_sample(context, x, y, sampler, scratch, sample);
                    if (log_tile != nullptr) {
                        log_tile->add_alpha(x, y, sample.alpha);
                    }
                    frame.beauty[p] += sample.beauty;
                    frame.beauty_squares[p] += sample.beauty * sample.beauty;
                    frame.alpha[p] += sample.alpha;
                    for (std::size_t a = 0; a < bound.size(); ++a) {
                        frame.aovs[a][p] += sample.aovs[a];
                        frame.aov_squares[a][p] += sample.aovs[a] * sample.aovs[a];
                    }
                    tile_invalid += sample.invalid;
                    tile_rays += sample.rays;
                    frame.depth[p] += sample.depth;
                    frame.normal[p] += sample.normal;
                    frame.albedo[p] += sample.albedo;
                }
                frame.done[p] = 1;
            }
        }
        if (sample.log != nullptr) {
            sample.log->finish();
        }
        invalid += tile_invalid;
        rays += tile_rays;
        const std::int64_t now = done += std::int64_t(x1 - x0) * (y1 - y0) * frame.samples;
        if (progress.report) {
            progress.report(now, total);
        }
    };

    tbb::task_arena arena(settings.threads > 0 ? settings.threads : tbb::task_arena::automatic);
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y, 1),
                          [&](const tbb::blocked_range<int>& r) {
                              for (int t = r.begin(); t != r.end(); ++t) {
                                  render_tile(t);
                              }
                          });
    });
    if (logging) {
        PathLogInfo info;
        info.width = settings.width;
        info.height = settings.height;
        info.x0 = w.x0, info.y0 = w.y0, info.x1 = w.x1, info.y1 = w.y1;
        info.sample_begin = settings.sample_begin;
        info.sample_end = settings.sample_end;
        info.prefix_length = settings.log_prefix_length;
        info.max_depth = settings.max_depth;
        info.roulette_start = effective_roulette_start(settings.roulette_start, settings.max_depth);
        info.seed = settings.seed;
        info.integrator = integrator_name(settings.integrator);
        info.sampler = sampler_name(settings.sampler);
        info.scene = settings.scene_name;
        info.camera = events.camera();
        info.kinds = events.kinds();
        frame.log = assemble_log(std::move(info), log_tiles, settings.threads);
        frame.has_log = true;
    }
    frame.invalid = invalid.load();
    frame.rays = rays.load();
    frame.partial = cancelled.load();
    return frame;
}

}  // namespace lpe::render
