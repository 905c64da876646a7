// Every ray of the renderer goes through Embree: one BVH over all meshes, closest-hit and
// occlusion queries. Thread-safe for queries once built.
#pragma once

#include "lpe/diagnostic.h"
#include "render/scene.h"

#include <memory>

namespace lpe::render {

struct Hit {
    float t = 0;
    unsigned mesh = 0;  ///< index into Scene::meshes
    unsigned triangle = 0;
    float b1 = 0, b2 = 0;  ///< barycentrics of the triangle's second and third vertex
};

class RayTracer {
public:
    /// Builds the BVH. Fails with a diagnostic if Embree reports an error.
    static Expected<std::shared_ptr<RayTracer>> create(const Scene& scene, int threads);
    ~RayTracer();
    RayTracer(const RayTracer&) = delete;
    RayTracer& operator=(const RayTracer&) = delete;

    /// The closest hit along origin + t * direction for t in (t_min, t_max), if any.
    bool intersect(Vec3 origin, Vec3 direction, float t_min, float t_max, Hit& hit) const;
    /// Whether anything blocks the segment (t_min, t_max).
    bool occluded(Vec3 origin, Vec3 direction, float t_min, float t_max) const;

    /// The Embree device and scene (opaque outside ray_tracer.cpp).
    struct Impl;

private:
    RayTracer() = default;
    std::unique_ptr<Impl> m_impl;
};

}  // namespace lpe::render
