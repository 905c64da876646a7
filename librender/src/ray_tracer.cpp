// The Embree 3 back end: device, one triangle geometry per mesh, rtcIntersect1/rtcOccluded1.
#include "render/ray_tracer.h"

#include <embree3/rtcore.h>

#include <cstring>
#include <limits>
#include <mutex>
#include <string>

namespace lpe::render {

struct RayTracer::Impl {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    std::mutex error_mutex;
    std::string first_error;

    ~Impl() {
        if (scene != nullptr) {
            rtcReleaseScene(scene);
        }
        if (device != nullptr) {
            rtcReleaseDevice(device);
        }
    }
};

namespace {

// Embree reports errors through a callback; keep the first one for the diagnostic.
void on_embree_error(void* user, RTCError code, const char* message) {
    auto* impl = static_cast<RayTracer::Impl*>(user);
    std::lock_guard<std::mutex> lock(impl->error_mutex);
    if (impl->first_error.empty()) {
        impl->first_error =
            "Embree error " + std::to_string(int(code)) + ": " + (message ? message : "");
    }
}

}  // namespace

Expected<std::shared_ptr<RayTracer>> RayTracer::create(const Scene& scene, int threads) {
    std::shared_ptr<RayTracer> tracer(new RayTracer());
    tracer->m_impl = std::make_unique<Impl>();
    Impl& impl = *tracer->m_impl;
    const std::string config = threads > 0 ? "threads=" + std::to_string(threads) : "";
    impl.device = rtcNewDevice(config.c_str());
    auto failed = [&](const std::string& what) {
        return Diagnostic{Severity::Error,
                          ErrorKind::SyntaxError,
                          what + (impl.first_error.empty() ? "" : ": " + impl.first_error),
                          {},
                          {}};
    };
    if (impl.device == nullptr) {
        return failed("cannot create the Embree device");
    }
    rtcSetDeviceErrorFunction(impl.device, on_embree_error, &impl);
    impl.scene = rtcNewScene(impl.device);
    rtcSetSceneBuildQuality(impl.scene, RTC_BUILD_QUALITY_MEDIUM);

    for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
        const Mesh& mesh = scene.meshes[i];
        RTCGeometry geometry = rtcNewGeometry(impl.device, RTC_GEOMETRY_TYPE_TRIANGLE);
        // Copies into Embree-owned buffers, which carry the padding its SIMD loads need.
        auto* positions = static_cast<float*>(
            rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                    3 * sizeof(float), mesh.positions.size()));
        auto* indices = static_cast<unsigned*>(
            rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                    3 * sizeof(unsigned), mesh.indices.size() / 3));
        if (positions == nullptr || indices == nullptr) {
            rtcReleaseGeometry(geometry);
            return failed("cannot allocate the geometry of mesh '" + mesh.name + "'");
        }
        for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
            positions[3 * v + 0] = mesh.positions[v].x;
            positions[3 * v + 1] = mesh.positions[v].y;
            positions[3 * v + 2] = mesh.positions[v].z;
        }
        std::memcpy(indices, mesh.indices.data(), mesh.indices.size() * sizeof(unsigned));
        rtcCommitGeometry(geometry);
        rtcAttachGeometryByID(impl.scene, geometry, unsigned(i));
        rtcReleaseGeometry(geometry);
    }
    rtcCommitScene(impl.scene);
    if (!impl.first_error.empty()) {
        return failed("cannot build the ray-tracing acceleration structure");
    }
    return tracer;
}

RayTracer::~RayTracer() = default;

bool RayTracer::intersect(Vec3 origin, Vec3 direction, float t_min, float t_max, Hit& hit) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh;
    rh.ray.org_x = origin.x, rh.ray.org_y = origin.y, rh.ray.org_z = origin.z;
    rh.ray.dir_x = direction.x, rh.ray.dir_y = direction.y, rh.ray.dir_z = direction.z;
    rh.ray.tnear = t_min;
    rh.ray.tfar = t_max;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.flags = 0;
    rh.ray.time = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(m_impl->scene, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
        return false;
    }
    hit.t = rh.ray.tfar;
    hit.mesh = rh.hit.geomID;
    hit.triangle = rh.hit.primID;
    hit.b1 = rh.hit.u;
    hit.b2 = rh.hit.v;
    return true;
}

bool RayTracer::occluded(Vec3 origin, Vec3 direction, float t_min, float t_max) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay ray;
    ray.org_x = origin.x, ray.org_y = origin.y, ray.org_z = origin.z;
    ray.dir_x = direction.x, ray.dir_y = direction.y, ray.dir_z = direction.z;
    ray.tnear = t_min;
    ray.tfar = t_max;
    ray.mask = 0xFFFFFFFFu;
    ray.flags = 0;
    ray.time = 0;
    rtcOccluded1(m_impl->scene, &context, &ray);
    // Embree sets tfar to -inf when the ray is blocked.
    return ray.tfar < 0;
}

}  // namespace lpe::render
