// Next-event estimation: choosing a light and a point on it, and the densities MIS needs when
// a BSDF ray finds the same light. Lights are the punctual lights, every emissive triangle of a
// material declared a light (one group, chosen by area times emitted luminance), and the
// environment. Emissive objects that are not lights (O events) are never sampled here.
#pragma once

#include "render/events.h"
#include "render/sampling.h"
#include "render/scene.h"

#include <vector>

namespace lpe::render {

struct LightSample {
    Rgb radiance;        ///< arriving at the shading point, before visibility
    Vec3 wi;             ///< unit direction towards the light
    float distance = 0;  ///< to the sampled point; infinity for directional and environment
    float pdf = 0;       ///< solid-angle density times the choice probability (delta: the
                         ///< choice probability alone)
    bool delta = false;  ///< a point, spot or directional light
    EventTable::KindId kind = 0;  ///< the emitter's vertex kind
};

class LightSampler {
public:
    LightSampler(const Scene& scene, const EventTable& events);

    bool empty() const { return m_choices == 0; }
    /// Samples a light as seen from point p. False when nothing could be sampled.
    bool sample(Vec3 p, float u_choice, float u1, float u2, LightSample& out) const;

    /// Density (solid angle, choice included) with which sample() picks the point y with
    /// geometric normal n_light on a light mesh triangle, seen from p.
    float pdf_area_light(
        std::size_t mesh, std::size_t triangle, Vec3 p, Vec3 y, Vec3 n_light) const;
    /// Density of sampling direction d towards the environment.
    float pdf_environment(Vec3 d) const;
    /// Radiance of the environment along d (d leaves the scene).
    Rgb environment(Vec3 d) const;

    /// Emitted radiance of a mesh triangle at uv, towards a viewer on the `front` side.
    Rgb emitted(std::size_t mesh, float u, float v, bool front) const;

private:
    const Scene& m_scene;
    const EventTable& m_events;
    int m_choices = 0;               ///< punctual lights + area group + environment
    float m_choice_probability = 0;  ///< 1 / m_choices, divided once
    bool m_has_area = false;
    bool m_has_environment = false;
    /// An emissive triangle with what sampling a point on it and its density need, computed
    /// once here instead of at every light sample.
    struct LightTriangle {
        std::uint32_t mesh = 0, triangle = 0;
        Vec3 p0, p1, p2;
        Vec3 n;          ///< unit geometric normal
        float area = 0;  ///< 0.5 * length(cross(p1 - p0, p2 - p0))
        /// choice probability * triangle probability / area: the area density of sampling a
        /// point here, computed in the order the per-sample expression used.
        float pdf_area = 0;
        Rgb emission;                 ///< the material's, when it has no emissive texture
        bool textured = false;        ///< an emissive texture: emitted() at the point's uvs
        bool double_sided = false;    ///< emits from the back face too
        EventTable::KindId kind = 0;  ///< the mesh's emission kind
    };
    std::vector<LightTriangle> m_triangles;
    Distribution1D m_triangle_choice;           ///< over m_triangles, by area * luminance
    std::vector<std::size_t> m_triangle_index;  ///< first entry of each mesh in m_triangles, or -1
    Distribution2D m_environment_map;  ///< over the equirectangular image, by luminance * sin
};

/// Equirectangular mapping: y is up, u = 0.5 looks down -z, v = 0 is straight up.
Vec3 direction_from_equirect(float u, float v);
void equirect_from_direction(Vec3 d, float& u, float& v);

}  // namespace lpe::render
