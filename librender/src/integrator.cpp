// The path loop. Each step has a heading; every contribution is one path signature: the
// camera, the lobes sampled so far, and the emitter (a light sample at vertex k ends in the
// light's vertex; a BSDF ray that reaches an emitter ends in that emitter's vertex).
#include "render/integrator.h"

#include "render/microfacet.h"

#include <limits>

namespace lpe::render {

bool parse_integrator(const std::string& name, IntegratorKind& out) {
    if (name == "mis") {
        out = IntegratorKind::Mis;
    } else if (name == "bsdf") {
        out = IntegratorKind::Bsdf;
    } else if (name == "light") {
        out = IntegratorKind::Light;
    } else {
        return false;
    }
    return true;
}

const char* integrator_name(IntegratorKind kind) {
    switch (kind) {
        case IntegratorKind::Mis:
            return "mis";
        case IntegratorKind::Bsdf:
            return "bsdf";
        case IntegratorKind::Light:
            return "light";
    }
    return "?";
}

namespace {

// The camera sample and the dimensions of the first two scattering vertices (light choice,
// light point, lobe choice and direction at each) are Sobol points; deeper vertices take
// independent numbers. Sobol dimensions cost about ten times as much as PCG32 numbers, and
// deep vertices gain little from stratification: on the peers' Cornell box (bench/peers,
// 128x128, mis, depth 8, seed sweeps), rel. RMSE x sqrt(spp) at 16 / 128 / 512 spp was 0.514 /
// 0.440 / 0.415 with every dimension Sobol, 0.515 / 0.446 / 0.419 with two vertices, 0.518 /
// 0.448 / 0.422 with one, 0.650 / 0.656 with the camera sample alone; and render() took 5.7 %
// (two vertices) and 7.8 % (one) fewer instructions on examples/cornell. Two vertices keep the
// one-bounce indirect light stratified for nearly all of the saving.
constexpr int kSobolVertices = 2;

constexpr float kInfinity = std::numeric_limits<float>::infinity();

float power_heuristic(float a, float b) {
    const float a2 = a * a, b2 = b * b;
    return a2 + b2 > 0 ? a2 / (a2 + b2) : 0.0f;
}

// Everything that survives one iteration of the path loop. The AOV states live in the thread's
// SampleScratch, so that starting a path allocates nothing.
struct PathState {
    explicit PathState(SampleScratch& scratch) : aov(scratch.aov) {}

    Rgb throughput{1.0f};
    int scattering_vertices = 0;       ///< R/T vertices on the path so far
    bool previous_delta = true;        ///< the last vertex was the camera or a singular lobe
    float previous_pdf = 0;            ///< lobe choice times lobe density of the last bounce
    Vec3 previous_point;               ///< where the last bounce happened
    int medium = -1;                   ///< material whose solid interior the ray is in
    std::vector<KindDfa::State>& aov;  ///< each AOV's automaton after the path's vertices
    /// The log key of the scattering vertices so far (when there is a log).
    PathKeyCache::Prefix log_prefix = PathKeyCache::kCameraPrefix;
};

// The surface at a hit, in world space.
struct SurfacePoint {
    Vec3 p;
    Vec3 ng;  ///< unit geometric normal, on the front (counter-clockwise) side
    Vec3 ns;  ///< unit shading normal, same side as ng
    float u = 0, v = 0;
};

SurfacePoint surface_at(const ShadingTriangles& triangles, const Hit& hit) {
    const ShadingTriangle& t = triangles.get(hit.mesh, hit.triangle);
    const float b0 = 1 - hit.b1 - hit.b2;
    SurfacePoint s;
    s.p = t.p0 * b0 + t.p1 * hit.b1 + t.p2 * hit.b2;
    s.ng = t.ng;
    s.ns = s.ng;
    if (triangles.has_normals(hit.mesh)) {
        const Vec3 n = t.n0 * b0 + t.n1 * hit.b1 + t.n2 * hit.b2;
        if (dot(n, n) > 0) {
            s.ns = normalize(n);
            if (dot(s.ns, s.ng) < 0) {
                s.ns = -s.ns;  // keep the shading normal on the geometric side
            }
        }
    }
    if (triangles.has_uvs(hit.mesh)) {
        s.u = t.uv[0] * b0 + t.uv[2] * hit.b1 + t.uv[4] * hit.b2;
        s.v = t.uv[1] * b0 + t.uv[3] * hit.b1 + t.uv[5] * hit.b2;
    }
    return s;
}

// An origin pushed off the surface along the side the new ray leaves on.
Vec3 offset_origin(Vec3 p, Vec3 ng, Vec3 direction) {
    const float scale = 1e-4f * std::max({1.0f, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    return p + ng * (dot(direction, ng) > 0 ? scale : -scale);
}

class Recorder {
public:
    Recorder(const RenderContext& context, SampleResult& result)
        : m_context(context), m_result(result) {}

    // Adds `value` as the path: prefix, then `scatter` (if any), then `emitter`.
    void add(const PathState& path, int scatter, EventTable::KindId emitter, Rgb value) {
        if (!value.is_finite()) {
            ++m_result.invalid;
            return;
        }
        if (value.is_black()) {
            return;
        }
        m_result.beauty += value;
        if (m_result.log != nullptr) {
            // The full signature: the path's vertices, the lobe of this estimate, the emitter.
            const EventTable::KindId lobe =
                scatter >= 0 ? EventTable::KindId(scatter) : PathKeyCache::kNoKind;
            m_result.log->add(m_result.log_x, m_result.log_y, path.log_prefix, lobe, emitter,
                              LogValue{value.r, value.g, value.b});
        }
        const std::vector<BoundAov>& aovs = *m_context.aovs;
        for (std::size_t a = 0; a < aovs.size(); ++a) {
            KindDfa::State s = path.aov[a];
            if (scatter >= 0) {
                s = aovs[a].dfa.next(s, EventTable::KindId(scatter));
            }
            s = aovs[a].dfa.next(s, emitter);
            if (aovs[a].dfa.accepting(s)) {
                m_result.aovs[a] += value;
            }
        }
    }

    void count_ray() { ++m_result.rays; }

    // Appends a scattering vertex to the path: to its AOV states and its log key.
    void scatter(PathState& path, EventTable::KindId kind) const {
        step(path, kind);
        if (m_result.log != nullptr) {
            path.log_prefix = m_result.log->extend(path.log_prefix, kind);
        }
    }

    // Appends a vertex to each AOV's automaton state.
    void step(PathState& path, EventTable::KindId kind) const {
        const std::vector<BoundAov>& aovs = *m_context.aovs;
        for (std::size_t a = 0; a < aovs.size(); ++a) {
            path.aov[a] = aovs[a].dfa.next(path.aov[a], kind);
        }
    }

private:
    const RenderContext& m_context;
    SampleResult& m_result;
};

// Next-event estimation at one vertex: one light sample, evaluated through every non-singular
// lobe, each lobe its own contribution with its own event. p is the shading point, ng its unit
// geometric normal on the viewer's side.
void estimate_direct(const RenderContext& c,
                     Recorder& recorder,
                     const PathState& path,
                     Vec3 p,
                     Vec3 ng,
                     const Frame& frame,
                     const SurfaceBsdf& bsdf,
                     std::size_t mesh,
                     Sampler& sampler) {
    LightSample ls;
    const float u_choice = sampler.next_1d();
    const Sample2 u = sampler.next_2d();
    if (!c.lights->sample(p, u_choice, u.u, u.v, ls) || ls.pdf <= 0 || ls.radiance.is_black()) {
        return;
    }
    const Vec3 wi = frame.to_local(ls.wi);
    // Which side of the surface the light is on, by the geometry the shadow ray sees.
    const float light_side = dot(ls.wi, ng);
    bool visible_known = false, visible = false;
    for (int j = 0; j < bsdf.lobe_count(); ++j) {
        const LobeKind lobe = bsdf.lobe(j);
        if (bsdf.lobe_probability(lobe) <= 0 || bsdf.is_delta(lobe)) {
            continue;
        }
        if (light_side == 0 || lobe_transmits(lobe) != (light_side < 0)) {
            // The shading normal puts the light on the other side than the geometry does: a
            // reflection lobe would light the surface from behind, a transmission lobe from in
            // front, and the contribution would carry the wrong event (C<TD>L at a smooth
            // sphere's silhouette). No contribution, as in PBRT-v3.
            continue;
        }
        const Rgb f = bsdf.eval(lobe, wi);
        if (f.is_black()) {
            continue;
        }
        if (!visible_known) {
            // The shadow ray runs from the offset origin to the sampled point and stops just
            // short of it. Measured from p instead, the offset (up to 1e-4 towards the
            // light) outran the 1e-4 relative margin for lights nearer than about one unit,
            // and the ray hit the light's own surface: such lights lit nothing by NEE.
            const Vec3 origin = offset_origin(p, ng, ls.wi);
            Vec3 shadow_wi = ls.wi;
            float t_max = kInfinity;
            if (!std::isinf(ls.distance)) {
                const Vec3 to_light = p + ls.wi * ls.distance - origin;
                const float length = std::sqrt(dot(to_light, to_light));
                shadow_wi = to_light / length;
                t_max = length * (1 - 1e-4f);
            }
            visible = !c.tracer->occluded(origin, shadow_wi, 0, t_max);
            visible_known = true;
            recorder.count_ray();
        }
        if (!visible) {
            return;
        }
        float weight = 1;
        if (c.integrator == IntegratorKind::Mis && !ls.delta) {
            weight = power_heuristic(ls.pdf, bsdf.lobe_probability(lobe) * bsdf.pdf(lobe, wi));
        }
        const Rgb value = path.throughput * f * ls.radiance * (std::abs(wi.z) * weight / ls.pdf);
        recorder.add(path, c.events->scatter(mesh, lobe), ls.kind, value);
    }
}

}  // namespace

void RenderContext::set_camera(const Camera& camera) {
    aspect = float(width) / float(height);
    tan_half_fov = std::tan(camera.yfov / 2);
    eye = camera.world_from_camera.point({0, 0, 0});
    forward = normalize(camera.world_from_camera.vector({0, 0, -1}));
}

void trace_sample(const RenderContext& c,
                  int x,
                  int y,
                  Sampler& sampler,
                  SampleScratch& scratch,
                  SampleResult& result) {
    const Scene& scene = *c.scene;
    result.beauty = {};
    result.alpha = 0;
    result.aovs.assign(c.aovs->size(), Rgb{});
    result.invalid = 0;
    result.rays = 0;
    result.depth = 0;
    result.normal = {};
    result.albedo = {};
    Recorder recorder(c, result);

    // Camera ray through a uniformly jittered point of the pixel (a box filter).
    const Sample2 film = sampler.next_2d();
    const float px = (float(x) + film.u) / float(c.width);
    const float py = (float(y) + film.v) / float(c.height);
    const Vec3 local{(2 * px - 1) * c.tan_half_fov * c.aspect, (1 - 2 * py) * c.tan_half_fov, -1};
    Vec3 origin = c.eye;
    Vec3 direction = normalize(scene.camera.world_from_camera.vector(local));

    PathState path(scratch);
    path.aov.resize(c.aovs->size());
    for (std::size_t a = 0; a < c.aovs->size(); ++a) {
        path.aov[a] = (*c.aovs)[a].dfa.start();
    }
    recorder.step(path, c.events->camera());
    const bool sample_lights = c.integrator != IntegratorKind::Bsdf && !c.lights->empty();
    // Emitters found by BSDF rays count for mis and bsdf; for light only when seen from the
    // camera, since light sampling alone cannot follow singular chains or find O emitters.
    auto counts_hit = [&](const PathState& p) {
        return p.scattering_vertices == 0 || c.integrator != IntegratorKind::Light;
    };

    for (;;) {
        // Intersect.
        Hit hit;
        ++result.rays;
        if (!c.tracer->intersect(origin, direction, 0, kInfinity, hit)) {
            // The ray leaves the scene: the environment, a B event.
            if (scene.environment.present() && counts_hit(path)) {
                float weight = 1;
                if (c.integrator == IntegratorKind::Mis && !path.previous_delta) {
                    weight =
                        power_heuristic(path.previous_pdf, c.lights->pdf_environment(direction));
                }
                recorder.add(path, -1, c.events->background(),
                             path.throughput * c.lights->environment(direction) * weight);
            }
            break;
        }
        const SurfacePoint sp = surface_at(*c.triangles, hit);
        const Mesh& mesh = scene.meshes[hit.mesh];
        const Material& material = scene.materials[std::size_t(mesh.material)];
        const Vec3 wo_world = -direction;
        const bool front = dot(wo_world, sp.ng) > 0;

        // Absorption inside a solid that the ray travelled through.
        if (path.medium >= 0) {
            const Material& medium = scene.materials[std::size_t(path.medium)];
            if (medium.attenuation_distance > 0) {
                const Rgb c_att = medium.attenuation_color;
                const float d = hit.t / medium.attenuation_distance;
                path.throughput *= Rgb(std::pow(std::max(c_att.r, 1e-6f), d),
                                       std::pow(std::max(c_att.g, 1e-6f), d),
                                       std::pow(std::max(c_att.b, 1e-6f), d));
            }
        }

        // Emission: an L event for light materials, an O event otherwise.
        if (!material.emission.is_black() && counts_hit(path)) {
            const Rgb le = c.lights->emitted(hit.mesh, sp.u, sp.v, front);
            if (!le.is_black()) {
                float weight = 1;
                if (material.is_light && c.integrator == IntegratorKind::Mis
                    && !path.previous_delta) {
                    const float pdf_light = c.lights->pdf_area_light(
                        hit.mesh, hit.triangle, path.previous_point, sp.p, sp.ng);
                    weight = power_heuristic(path.previous_pdf, pdf_light);
                }
                recorder.add(path, -1, c.events->emission(hit.mesh), path.throughput * le * weight);
            }
        }
        if (path.scattering_vertices >= c.max_depth) {
            break;
        }

        // The BSDF, in a frame whose normal faces the viewer.
        const Vec3 n = front ? sp.ns : -sp.ns;
        const Vec3 ng_view = front ? sp.ng : -sp.ng;
        Frame frame(n);
        if (dot(frame.n, wo_world) <= 0) {
            frame = Frame(ng_view);  // shading normal facing away from the viewer
        }
        Rgb base = material.base_color;
        if (material.base_color_texture >= 0) {
            base *= scene.textures[std::size_t(material.base_color_texture)]->sample(sp.u, sp.v);
        }
        const SurfaceBsdf bsdf(material, (*c.albedo)[std::size_t(mesh.material)],
                               (*c.bsdf_constants)[std::size_t(mesh.material)], base,
                               frame.to_local(wo_world), front);
        if (path.scattering_vertices == 0) {
            // Coverage and the data layers come from the camera ray's hit.
            result.alpha = 1;
            result.depth = dot(sp.p - c.eye, c.forward);
            result.normal = frame.n;
            result.albedo = base;
        }

        // Next-event estimation.
        if (sample_lights) {
            // The shading point with the normal on the viewer's side, passed as two vectors:
            // a copy of the whole SurfacePoint was a store-forwarding stall at every hit.
            estimate_direct(c, recorder, path, sp.p, ng_view, frame, bsdf, hit.mesh, sampler);
        }

        // Sample a lobe and a direction; the lobe is the vertex's event.
        LobeKind lobe = LobeKind::Diffuse;
        if (!bsdf.choose_lobe(sampler.next_1d(), lobe)) {
            break;
        }
        const Sample2 u = sampler.next_2d();
        const LobeSample s = bsdf.sample(lobe, u.u, u.v);
        if (s.pdf <= 0 || s.weight.is_black()) {
            break;
        }
        direction = normalize(frame.to_world(s.wi));
        const float side = dot(direction, ng_view);
        if (side == 0 || lobe_transmits(lobe) != (side < 0)) {
            // A direction the shading normal calls reflected but the geometry calls
            // transmitted, or the other way round: the path would go on with the wrong event.
            // Ended, as next-event estimation skips such lights.
            break;
        }
        const float p_lobe = bsdf.lobe_probability(lobe);
        path.throughput *= s.weight / p_lobe;
        recorder.scatter(path, c.events->scatter(hit.mesh, lobe));
        path.scattering_vertices += 1;
        if (path.scattering_vertices == kSobolVertices) {
            sampler.continue_independent();
        }
        path.previous_delta = bsdf.is_delta(lobe);
        path.previous_pdf = p_lobe * s.pdf;
        path.previous_point = sp.p;
        origin = offset_origin(sp.p, sp.ng, direction);

        // Entering or leaving a solid refracting volume.
        if (lobe == LobeKind::Transmission && !material.thin_walled) {
            path.medium = dot(direction, sp.ng) < 0 ? mesh.material : -1;
        }

        // Russian roulette from the context's start on (kDefaultRouletteStart says why 5),
        // keeping the estimate unbiased.
        if (path.scattering_vertices >= c.roulette_start) {
            const float q = std::min(0.95f, path.throughput.max_component());
            if (sampler.next_1d() >= q) {
                break;
            }
            path.throughput = path.throughput / q;
        }
        if (!path.throughput.is_finite()) {
            ++result.invalid;
            break;
        }
    }
}

}  // namespace lpe::render
