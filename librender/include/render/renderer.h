// Rendering a frame: tiles over oneTBB, each pixel's samples in order from its own random
// streams, so the image is the same for any thread count and tile order.
#pragma once

#include "lpe/automaton.h"
#include "lpe/diagnostic.h"
#include "render/integrator.h"
#include "render/scene.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace lpe::render {

struct Crop {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< pixel window [x0, x1) x [y0, y1); empty = whole
    bool empty() const { return x1 <= x0 || y1 <= y0; }
};

struct RenderSettings {
    int width = 256, height = 256;
    int sample_begin = 0, sample_end = 16;  ///< sample indices [begin, end)
    int max_depth = 8;
    /// The first scattering vertex at which Russian roulette may end a path (>= 1; a start past
    /// max_depth runs no roulette). Changes the noise and the path log's entries, not the
    /// expected image.
    int roulette_start = kDefaultRouletteStart;
    std::uint64_t seed = 0;
    IntegratorKind integrator = IntegratorKind::Mis;
    SamplerKind sampler = SamplerKind::Sobol;
    int threads = 0;  ///< 0 = all cores
    Crop crop;
    int log_prefix_length = -1;  ///< K of the path log; -1 = no path log
    std::string scene_name;      ///< recorded in the path log
};

/// A render-time AOV to evaluate while rendering.
struct AovRequest {
    std::string name;
    CompiledExpression expression;
};

/// Progress of a render, reported from worker threads (rate-limited by the caller).
struct Progress {
    std::function<void(std::int64_t done, std::int64_t total)> report;  ///< pixel-samples
    const std::atomic<bool>* cancel = nullptr;  ///< set to stop at the next tile
};

/// The accumulated frame. Sums over the rendered samples; divide by `samples` for the mean.
struct RenderedFrame {
    int width = 0, height = 0;
    Crop window;                      ///< the pixels actually rendered
    int samples = 0;                  ///< per pixel
    bool partial = false;             ///< cancelled before every tile finished
    std::vector<Rgb> beauty;          ///< sums, width * height
    std::vector<Rgb> beauty_squares;  ///< sums of squares, for the variance of the mean
    std::vector<float> alpha;         ///< sums
    std::vector<std::uint8_t> done;   ///< per pixel: rendered
    std::vector<std::string> aov_names, aov_expressions;
    std::vector<std::vector<Rgb>> aovs;         ///< sums, one image per AOV
    std::vector<std::vector<Rgb>> aov_squares;  ///< sums of squares, one image per AOV
    std::uint64_t invalid = 0;                  ///< NaN or infinite contributions dropped
    std::uint64_t rays = 0;                     ///< closest-hit and shadow rays traced
    std::vector<float> depth;                   ///< sums of the camera-ray hit depth
    std::vector<Vec3> normal;                   ///< sums of the camera-ray hit normal
    std::vector<Rgb> albedo;                    ///< sums of the camera-ray hit albedo
    std::vector<std::string> warnings;  ///< e.g. AOVs matching nothing this scene can produce
    bool has_log = false;
    PathLog log;  ///< the path log, when asked for
};

/// Renders `scene`. Errors come from Embree; AOVs that cannot match any path of this scene
/// become warnings in the frame.
Expected<RenderedFrame> render(const Scene& scene,
                               const RenderSettings& settings,
                               const std::vector<AovRequest>& aovs,
                               const Progress& progress);

}  // namespace lpe::render
