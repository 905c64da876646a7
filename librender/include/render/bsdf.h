// The layered surface model, split into lobes. Each lobe is one light path event: diffuse
// reflection R:D, specular reflection R:G/R:S (dielectric and metal), transmission T:G/T:S,
// diffuse transmission T:D, coat R:G/R:S with lobe label coat, sheen R:G with lobe label sheen.
//
// Layering follows glTF's material model with albedo scaling: what a top layer (coat, then
// sheen, then the dielectric specular) reflects at the outgoing angle is taken from what the
// layers below receive, using each top lobe's directional albedo, tabulated per material by
// quadrature. Energy is therefore never created; rough lobes lose some (single scattering).
//
// All directions are in the local shading frame, z = the normal on the side of wo (wo.z > 0).
#pragma once

#include "lpe/alphabet.h"
#include "render/math.h"
#include "render/scene.h"

#include <array>
#include <cstdint>

namespace lpe::render {

enum class LobeKind : std::uint8_t {
    Diffuse,
    Specular,
    Transmission,
    DiffuseTransmission,
    Coat,
    Sheen,
};
constexpr int kLobeCount = 6;

/// Whether the lobe sends light through the surface (a T event) rather than back (an R event).
constexpr bool lobe_transmits(LobeKind lobe) {
    return lobe == LobeKind::Transmission || lobe == LobeKind::DiffuseTransmission;
}

/// The event, scattering type and lobe label a lobe of `material` records.
Vertex lobe_vertex(LobeKind lobe, const Material& material);
/// Whether the lobe of `material` is a delta distribution (roughness exactly 0).
bool lobe_is_delta(LobeKind lobe, const Material& material);

/// Directional albedo of the top layers of one material over cos(theta_o), for albedo scaling.
struct AlbedoTables {
    static constexpr int kSize = 32;
    std::array<float, kSize> coat{};
    std::array<float, kSize> sheen{};
    std::array<float, kSize> specular_outside{};  ///< dielectric specular seen from outside
    std::array<float, kSize> specular_inside{};   ///< ... from inside a solid (eta inverted)

    /// Tabulates the tables for `material` (deterministic quadrature).
    static AlbedoTables compute(const Material& material);
    static float lookup(const std::array<float, kSize>& table, float cos_o);

    /// Where cos(theta_o) falls between two entries: the tables share one axis, so a point that
    /// reads several of them finds the position once.
    struct Position {
        int i = 0, j = 0;  ///< the entries on either side
        float f = 0;       ///< weight of entry j
    };
    /// Inline: returned from a call, the struct's two ints were stored separately and
    /// reloaded as one 64-bit word, a store-forwarding stall at every hit.
    static Position locate(float cos_o) {
        const float x = std::clamp(cos_o, 0.0f, 1.0f) * kSize - 0.5f;
        Position at;
        // x >= -0.5, so truncation differs from floor only on (-1, 0), where both clamp to 0
        // (floor without SSE4.1 is a long instruction sequence).
        at.i = std::clamp(int(x), 0, kSize - 1);
        at.j = std::min(at.i + 1, kSize - 1);
        at.f = std::clamp(x - float(at.i), 0.0f, 1.0f);
        return at;
    }
    /// The same as lookup(table, cos_o) for the cos_o that `at` was located from.
    static float lookup(const std::array<float, kSize>& table, Position at) {
        return table[at.i] * (1 - at.f) + table[at.j] * at.f;
    }
};

/// What the lobe weights of one material need that does not depend on the shading point,
/// computed once per material: SurfaceBsdf is built at every hit.
struct BsdfConstants {
    // The material's factors clamped to [0, 1], as the weights use them.
    float coat = 0, metal = 0, transmission = 0, diffuse_transmission = 0;
    float sheen_max = 0;                     ///< max_component(sheen_color)
    float diffuse_transmission_average = 0;  ///< diffuse_transmission_color.average()
    float eta_entering = 1;                  ///< SurfaceBsdf's eta when wo is on the front side
    float eta_leaving = 1;                   ///< ... on the back side (1 / ior for solids)
    /// lobe_can_scatter() of each lobe: where false, the lobe's weight is never positive, so
    /// it is not computed (its probability is 0 either way).
    std::array<bool, kLobeCount> present{};
    std::array<std::uint8_t, kLobeCount> present_lobes{};  ///< the present lobes, in order
    int present_count = 0;
    std::array<bool, kLobeCount> delta{};  ///< lobe_is_delta() of each lobe
    /// The layers above the base scale nothing at any angle: the coat and sheen factors are 0
    /// (times finite, non-negative table entries) and the dielectric specular tables hold only
    /// +0. The albedo lookups then give the same bits as zeros, so SurfaceBsdf skips them (a
    /// Lambertian surface, say). Set only from the tables, never by the reference constructor.
    bool flat_albedo = false;

    /// The constants of `material`; `tables` (AlbedoTables::compute(material)) decide
    /// flat_albedo, which stays false without them.
    static BsdfConstants compute(const Material& material, const AlbedoTables* tables = nullptr);
};

/// One lobe's sample: the direction, f * |cos| / pdf, and the pdf (0 for a failed sample).
struct LobeSample {
    Vec3 wi;
    Rgb weight;
    float pdf = 0;
};

/// The BSDF at one shading point.
class SurfaceBsdf {
public:
    /// `base_color` already includes the texture; `entering` is whether wo is on the
    /// geometric front side (it selects eta for solids).
    SurfaceBsdf(const Material& material,
                const AlbedoTables& tables,
                Rgb base_color,
                Vec3 wo,
                bool entering);
    /// The same BSDF, with the material's constants computed beforehand (`constants` must be
    /// BsdfConstants::compute(material) or BsdfConstants::compute(material, &tables)).
    SurfaceBsdf(const Material& material,
                const AlbedoTables& tables,
                const BsdfConstants& constants,
                Rgb base_color,
                Vec3 wo,
                bool entering);

    /// Probability of choosing each lobe when sampling (0 for absent lobes); sums to 1 unless
    /// the surface is black.
    float lobe_probability(LobeKind lobe) const { return m_probability[int(lobe)]; }
    bool is_delta(LobeKind lobe) const { return m_delta[int(lobe)]; }
    /// Chooses a lobe from u; false when the surface reflects nothing.
    bool choose_lobe(float u, LobeKind& lobe) const;
    /// The lobes the material can scatter by, in LobeKind order: every other lobe has
    /// probability 0, so loops over lobes need only visit these.
    int lobe_count() const { return m_lobe_count; }
    LobeKind lobe(int j) const { return LobeKind(m_lobes[std::size_t(j)]); }

    /// f of one lobe (no cosine); 0 for delta lobes.
    Rgb eval(LobeKind lobe, Vec3 wi) const {
        // The diffuse lobe, the one nearly every hit evaluates, inline; the others out of line.
        return lobe == LobeKind::Diffuse ? eval_diffuse(wi) : eval_other(lobe, wi);
    }
    /// Solid-angle density of sampling wi from this lobe (not including lobe_probability).
    float pdf(LobeKind lobe, Vec3 wi) const {
        return lobe == LobeKind::Diffuse ? pdf_diffuse(wi) : pdf_other(lobe, wi);
    }
    /// Samples one lobe. For delta lobes pdf is 1 and weight the reflectance.
    LobeSample sample(LobeKind lobe, float u1, float u2) const;

private:
    bool lobe_absent(LobeKind lobe) const {
        return m_probability[int(lobe)] <= 0 || m_delta[int(lobe)];
    }
    Rgb eval_diffuse(Vec3 wi) const {
        if (lobe_absent(LobeKind::Diffuse) || !(wi.z > 0)) {
            return {};
        }
        return m_base * (m_diffuse_part * (1 - m_diffuse_transmission) * kInvPi);
    }
    float pdf_diffuse(Vec3 wi) const {
        return lobe_absent(LobeKind::Diffuse) || !(wi.z > 0) ? 0.0f : wi.z * kInvPi;
    }
    LobeSample sample_diffuse(float u1, float u2) const;
    Rgb eval_other(LobeKind lobe, Vec3 wi) const;
    float pdf_other(LobeKind lobe, Vec3 wi) const;
    Rgb eval_specular(Vec3 wi) const;
    Rgb eval_transmission(Vec3 wi) const;
    Rgb eval_coat(Vec3 wi) const;
    Rgb eval_sheen(Vec3 wi) const;
    Rgb specular_fresnel(float cos_h) const;
    float dielectric_fresnel(float cos_h) const;

    const Material& m_material;
    Rgb m_base;
    Vec3 m_wo;
    float m_eta;    ///< relative index across the surface from wo's side (1 for thin walls)
    float m_alpha;  ///< base roughness squared
    float m_scale_below_coat;      ///< 1 - clearcoat * E_coat(cos_o)
    float m_scale_below_sheen;     ///< the above times 1 - max(sheen) * E_sheen(cos_o)
    float m_scale_below_specular;  ///< 1 - E_specular(cos_o), for the diffuse lobes
    float m_diffuse_part;          ///< what the layers above leave the two diffuse lobes
    float m_diffuse_transmission;  ///< the material's factor clamped to [0, 1]
    /// 1 / max(1, E_sheen(cos_o)): Charlie sheen with Ashikhmin's visibility returns more than
    /// it receives near grazing (E about 1.4 at sheen roughness 0.3), scaled down to 1 there.
    float m_sheen_normalisation;
    std::array<float, kLobeCount> m_probability{};
    std::array<bool, kLobeCount> m_delta{};
    std::array<std::uint8_t, kLobeCount> m_lobes{};
    int m_lobe_count = 0;
};

}  // namespace lpe::render
