// The path tracer: one camera sample at a time, every contribution recorded with its path
// signature into the beauty and the render-time AOVs whose automata accept it.
#pragma once

#include "lpe/automaton.h"
#include "lpe/path_log.h"
#include "render/bsdf.h"
#include "render/events.h"
#include "render/lights.h"
#include "render/ray_tracer.h"
#include "render/sampler.h"
#include "render/scene.h"
#include "render/shading_triangles.h"

#include <cstdint>
#include <string>
#include <vector>

namespace lpe::render {

enum class IntegratorKind {
    Mis,    ///< next-event estimation and BSDF sampling, power-heuristic MIS
    Bsdf,   ///< BSDF sampling only: delta lights are never found
    Light,  ///< light sampling only: singular chains and non-light emitters are never found
};

/// Russian roulette's default start: paths keep their first four scattering vertices (Mitsuba 3's
/// default rr_depth is also 5). Measured on the peers' Cornell box and examples/cornell (sobol
/// sampler, max depth 8): starting at 3, 4, 5 or never, the render() instructions times the
/// squared relative error, i.e. the time to a given error, were 174, 154, 145 and 153 on the first
/// (5 beats 3 by 1.2x) and 15.0 against 13.8 (3 against 5) on the second. At 3, too many paths
/// died while they still carried most of their light. A later start costs the path log entries:
/// docs/pathlog.md 6 measures both.
constexpr int kDefaultRouletteStart = 5;

/// Parses "mis", "bsdf", "light".
bool parse_integrator(const std::string& name, IntegratorKind& out);
const char* integrator_name(IntegratorKind kind);

/// A render-time AOV: an expression bound to the scene's vertex kinds.
struct BoundAov {
    std::string name;
    std::string expression;
    KindDfa dfa;
};

/// What one camera sample produced for one pixel.
struct SampleResult {
    Rgb beauty;
    float alpha = 0;            ///< 1 when the camera ray hit geometry
    std::vector<Rgb> aovs;      ///< one per BoundAov
    std::uint32_t invalid = 0;  ///< NaN or infinite contributions dropped
    std::uint32_t rays = 0;     ///< closest-hit and shadow rays traced
    // What the camera ray hit first (zero where it hit nothing), for the data layers.
    float depth = 0;  ///< distance along the camera's view axis
    Vec3 normal;      ///< world-space shading normal, facing the camera
    Rgb albedo;       ///< base colour (textured)
    // Where contributions also go into the path log (null: no log): the thread's key cache,
    // filling the tile of pixel (log_x, log_y).
    PathKeyCache* log = nullptr;
    int log_x = 0, log_y = 0;
};

/// Memory that trace_sample reuses from one sample to the next, so that a sample allocates
/// nothing once the first few have grown it. Keep one per thread (the renderer keeps one per
/// tile); the contents mean nothing between calls.
struct SampleScratch {
    std::vector<KindDfa::State> aov;  ///< each AOV's automaton state along the path
};

/// Everything a sample needs, shared read-only by all threads.
struct RenderContext {
    const Scene* scene = nullptr;
    const ShadingTriangles* triangles = nullptr;  ///< of *scene
    const RayTracer* tracer = nullptr;
    const EventTable* events = nullptr;
    const LightSampler* lights = nullptr;
    const std::vector<AlbedoTables>* albedo = nullptr;           ///< one per material
    const std::vector<BsdfConstants>* bsdf_constants = nullptr;  ///< one per material
    const std::vector<BoundAov>* aovs = nullptr;
    IntegratorKind integrator = IntegratorKind::Mis;
    int max_depth = 8;  ///< most scattering vertices in a path
    /// From this many scattering vertices on, Russian roulette may end a path after each bounce.
    int roulette_start = kDefaultRouletteStart;
    int width = 0, height = 0;
    // The camera's constants, computed once per frame rather than once per sample.
    float aspect = 1;        ///< width / height
    float tan_half_fov = 0;  ///< tan(yfov / 2)
    Vec3 eye;                ///< the camera's position in world space
    Vec3 forward{0, 0, -1};  ///< unit view axis in world space
    /// Fills the four camera fields above; width and height must be set first.
    void set_camera(const Camera& camera);
};

/// Traces one sample of pixel (x, y), drawing its random numbers from `sampler`.
void trace_sample(const RenderContext& context,
                  int x,
                  int y,
                  Sampler& sampler,
                  SampleScratch& scratch,
                  SampleResult& result);

}  // namespace lpe::render
