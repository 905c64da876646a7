// GGX evaluation and visible-normal sampling; dielectric Fresnel and refraction.
#include "render/microfacet.h"

#include "render/sampling.h"

namespace lpe::render {

float Ggx::d(Vec3 h) const {
    if (h.z <= 0) {
        return 0;
    }
    // 1 + cos^2 (a^2 - 1) written as sin^2 + a^2 cos^2, which keeps its precision near the
    // peak for tiny alpha (the other form cancels to 0 in float and returns infinity).
    const float a2 = m_alpha * m_alpha;
    const float len2 = dot(h, h);
    const float t = (h.x * h.x + h.y * h.y + a2 * h.z * h.z) / len2;
    return a2 / (kPi * t * t);
}

float Ggx::lambda(Vec3 w) const {
    const float c2 = w.z * w.z;
    if (c2 <= 0) {
        return 1e8f;
    }
    const float tan2 = (w.x * w.x + w.y * w.y) / c2;
    return (std::sqrt(1 + m_alpha * m_alpha * tan2) - 1) / 2;
}

float Ggx::pdf_visible(Vec3 wo, Vec3 h) const {
    const float cos_o = std::abs(wo.z);
    if (cos_o <= 0) {
        return 0;
    }
    return g1(wo) * std::max(0.0f, dot(wo, h)) * d(h) / cos_o;
}

Vec3 Ggx::sample_visible(Vec3 wo, float u1, float u2) const {
    // Stretch to the unit-roughness configuration, sample the projected hemisphere, unstretch.
    const Vec3 wh = normalize(Vec3{m_alpha * wo.x, m_alpha * wo.y, wo.z});
    const float len2 = wh.x * wh.x + wh.y * wh.y;
    const Vec3 t1 = len2 > 0 ? Vec3{-wh.y, wh.x, 0} / std::sqrt(len2) : Vec3{1, 0, 0};
    const Vec3 t2 = cross(wh, t1);
    const float r = std::sqrt(u1);
    float sin_phi = 0, cos_phi = 0;
    sin_cos_turn(u2, sin_phi, cos_phi);  // phi = 2 pi u2
    float p1 = r * cos_phi;
    float p2 = r * sin_phi;
    const float s = (1 + wh.z) / 2;
    p2 = (1 - s) * std::sqrt(std::max(0.0f, 1 - p1 * p1)) + s * p2;
    const float p3 = std::sqrt(std::max(0.0f, 1 - p1 * p1 - p2 * p2));
    const Vec3 nh = t1 * p1 + t2 * p2 + wh * p3;
    return normalize(Vec3{m_alpha * nh.x, m_alpha * nh.y, std::max(1e-6f, nh.z)});
}

float fresnel_dielectric(float cos_i, float eta) {
    cos_i = std::clamp(cos_i, -1.0f, 1.0f);
    if (cos_i < 0) {
        eta = 1 / eta;
        cos_i = -cos_i;
    }
    const float sin2_i = 1 - cos_i * cos_i;
    const float sin2_t = sin2_i / (eta * eta);
    if (sin2_t >= 1) {
        return 1;
    }
    const float cos_t = std::sqrt(std::max(0.0f, 1 - sin2_t));
    const float r_parallel = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    const float r_perpendicular = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    return (r_parallel * r_parallel + r_perpendicular * r_perpendicular) / 2;
}

bool refract(Vec3 w, Vec3 n, float eta, Vec3& out) {
    float cos_i = dot(n, w);
    if (cos_i < 0) {
        eta = 1 / eta;
        cos_i = -cos_i;
        n = -n;
    }
    const float sin2_i = std::max(0.0f, 1 - cos_i * cos_i);
    const float sin2_t = sin2_i / (eta * eta);
    if (sin2_t >= 1) {
        return false;
    }
    const float cos_t = std::sqrt(1 - sin2_t);
    out = -w / eta + n * (cos_i / eta - cos_t);
    return true;
}

}  // namespace lpe::render
