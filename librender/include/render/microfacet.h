// The GGX (Trowbridge-Reitz) microfacet distribution in a local frame (normal = +z), with
// Smith's masking and visible-normal sampling (Heitz 2018).
#pragma once

#include "render/math.h"

namespace lpe::render {

/// Smallest alpha used in the formulas: below it float arithmetic breaks down. Rougher than
/// zero still means a glossy (G) lobe; roughness exactly 0 is a singular (S) lobe instead.
constexpr float kMinAlpha = 1e-4f;

class Ggx {
public:
    explicit Ggx(float alpha) : m_alpha(std::max(alpha, kMinAlpha)) {}

    float alpha() const { return m_alpha; }
    /// Normal distribution D(h), h in the upper hemisphere.
    float d(Vec3 h) const;
    /// Smith Lambda(w).
    float lambda(Vec3 w) const;
    float g1(Vec3 w) const { return 1 / (1 + lambda(w)); }
    /// Height-correlated masking-shadowing G2(wo, wi).
    float g(Vec3 wo, Vec3 wi) const { return 1 / (1 + lambda(wo) + lambda(wi)); }
    /// Density of visible normals seen from wo: G1(wo) max(0, wo.h) D(h) / |wo.z|.
    float pdf_visible(Vec3 wo, Vec3 h) const;
    /// A visible normal for wo (wo.z > 0 expected; flip wo for the lower hemisphere).
    Vec3 sample_visible(Vec3 wo, float u1, float u2) const;

private:
    float m_alpha;
};

/// Unpolarised Fresnel reflectance of a dielectric interface; cos_i > 0 is on the side whose
/// relative index is eta (n_transmitted / n_incident). 1 at total internal reflection.
float fresnel_dielectric(float cos_i, float eta);

/// Schlick's approximation with reflectance f0 at normal incidence.
inline Rgb fresnel_schlick(Rgb f0, float cos_i) {
    const float m = std::clamp(1 - cos_i, 0.0f, 1.0f);
    const float m5 = (m * m) * (m * m) * m;
    return f0 + (Rgb(1.0f) - f0) * m5;
}

/// Mirror reflection of w about n.
inline Vec3 reflect(Vec3 w, Vec3 n) {
    return n * (2 * dot(w, n)) - w;
}

/// Refraction of w (pointing away from the surface) through normal n with relative index eta;
/// false on total internal reflection.
bool refract(Vec3 w, Vec3 n, float eta, Vec3& out);

}  // namespace lpe::render
