// The lobes of the layered surface: evaluation, densities, sampling, and the albedo tables
// that keep the layering energy-conserving.
#include "render/bsdf.h"

#include "render/events.h"
#include "render/microfacet.h"
#include "render/sampling.h"

namespace lpe::render {

namespace {

constexpr float kCoatIor = 1.5f;
/// The smallest cos(theta_o) a SurfaceBsdf sees (it clamps wo.z): the tables' grazing end.
constexpr float kGrazingCos = 1e-6f;

float max_component(Rgb c) {
    return c.max_component();
}

// Charlie sheen distribution (Estevez and Kulla 2017) with Ashikhmin's visibility term.
float sheen_d(float alpha, float cos_h) {
    const float inv = 1 / alpha;
    const float sin2 = std::max(0.0f, 1 - cos_h * cos_h);
    return (2 + inv) * std::pow(sin2, inv / 2) / (2 * kPi);
}

float sheen_v(float cos_o, float cos_i) {
    return 1 / (4 * (cos_i + cos_o - cos_i * cos_o));
}

float sheen_alpha(const Material& m) {
    return std::max(m.sheen_roughness * m.sheen_roughness, 1e-3f);
}

// Directional albedos of a GGX reflection lobe with N scalar Fresnel terms fresnel(cos_h, k),
// k < N, by stratified sampling of visible normals. The terms share the samples, so that the
// two sides of a dielectric cost one pass.
template <int N, typename FresnelFn>
std::array<float, N> ggx_albedo(float alpha, float cos_o, FresnelFn fresnel) {
    constexpr int kStrata = 24;
    const Ggx ggx(alpha);
    const Vec3 wo{std::sqrt(std::max(0.0f, 1 - cos_o * cos_o)), 0, cos_o};
    const float g1_o = ggx.g1(wo);
    std::array<double, N> sum{};
    for (int i = 0; i < kStrata; ++i) {
        for (int j = 0; j < kStrata; ++j) {
            const Vec3 h =
                ggx.sample_visible(wo, (float(i) + 0.5f) / kStrata, (float(j) + 0.5f) / kStrata);
            const Vec3 wi = reflect(wo, h);
            if (wi.z <= 0) {
                continue;
            }
            // f cos / pdf for visible-normal sampling reduces to F G2 / G1(wo).
            const float cos_h = dot(wo, h), g = ggx.g(wo, wi);
            for (int k = 0; k < N; ++k) {
                sum[k] += fresnel(cos_h, k) * g / g1_o;
            }
        }
    }
    std::array<float, N> albedo{};
    for (int k = 0; k < N; ++k) {
        albedo[k] = float(sum[k] / (kStrata * kStrata));
    }
    return albedo;
}

// Directional albedo of the sheen lobe, the integral of f cos_i over the hemisphere, by the
// midpoint rule in (cos_i, phi) with cos_i = s^2: dense near grazing, where the lobe peaks. (The
// cosine-weighted 24 x 24 grid this replaces underestimated it by 10 to 30 %, and all but
// missed the narrowest lobes, so the layers below kept light the sheen also returned.) Not
// clamped to 1: near grazing the lobe returns more than it receives, and SurfaceBsdf divides
// that excess out (m_sheen_normalisation).
float sheen_albedo(float alpha, float cos_o) {
    constexpr int kRings = 24, kSegments = 32;
    const Vec3 wo{std::sqrt(std::max(0.0f, 1 - cos_o * cos_o)), 0, cos_o};
    double sum = 0;
    for (int i = 0; i < kRings; ++i) {
        const float s = (float(i) + 0.5f) / kRings;
        const float cos_i = s * s, d_cos_i = 2 * s / kRings;
        const float sin_i = std::sqrt(std::max(0.0f, 1 - cos_i * cos_i));
        for (int j = 0; j < kSegments; ++j) {
            const float phi = 2 * kPi * (float(j) + 0.5f) / kSegments;
            const Vec3 wi{sin_i * std::cos(phi), sin_i * std::sin(phi), cos_i};
            const Vec3 h = normalize(wo + wi);
            sum += double(sheen_d(alpha, h.z) * sheen_v(cos_o, cos_i) * cos_i * d_cos_i);
        }
    }
    return float(sum * 2 * kPi / kSegments);
}

float dielectric_specular_scalar(const Material& m, float cos_h, float eta) {
    return m.specular * max_component(m.specular_color) * fresnel_dielectric(cos_h, eta);
}

// Whether the GGX albedo of dielectric_specular_scalar() is exactly +0 on both sides: a zero
// factor times a Fresnel term that is finite for a finite positive index, summed from +0.
bool no_rough_dielectric_specular(const Material& m) {
    return m.specular * max_component(m.specular_color) == 0 && m.ior > 0 && std::isfinite(m.ior)
           && std::isfinite(1 / m.ior);
}

// The constants with every lobe's weight computed, present or not: the constructor without
// precomputed constants is the reference that method_limits_test checks lobe_can_scatter()
// against, and that bsdf_constants_test checks the pruned constructor against.
void list_present(BsdfConstants& k) {
    k.present_count = 0;
    for (int i = 0; i < kLobeCount; ++i) {
        if (k.present[i]) {
            k.present_lobes[k.present_count++] = std::uint8_t(i);
        }
    }
}

BsdfConstants every_lobe(BsdfConstants k) {
    k.present.fill(true);
    list_present(k);
    k.flat_albedo = false;
    return k;
}

// Whether every entry is finite and not negative: then 0 times it is +0.
bool finite_non_negative(const std::array<float, AlbedoTables::kSize>& table) {
    return std::all_of(table.begin(), table.end(),
                       [](float x) { return std::isfinite(x) && x >= 0; });
}

// Whether every entry is +0 (not -0): then a lookup, (1 - f) * a + f * b, is +0.
bool all_positive_zero(const std::array<float, AlbedoTables::kSize>& table) {
    return std::all_of(table.begin(), table.end(),
                       [](float x) { return x == 0 && !std::signbit(x); });
}

}  // namespace

Vertex lobe_vertex(LobeKind lobe, const Material& material) {
    Vertex v;
    switch (lobe) {
        case LobeKind::Diffuse:
            v.event = EventType::Reflection, v.scatter = Scatter::Diffuse;
            break;
        case LobeKind::Specular:
            v.event = EventType::Reflection;
            v.scatter = material.roughness == 0 ? Scatter::Singular : Scatter::Glossy;
            break;
        case LobeKind::Transmission:
            v.event = EventType::Transmission;
            v.scatter = material.roughness == 0 ? Scatter::Singular : Scatter::Glossy;
            break;
        case LobeKind::DiffuseTransmission:
            v.event = EventType::Transmission, v.scatter = Scatter::Diffuse;
            break;
        case LobeKind::Coat:
            v.event = EventType::Reflection;
            v.scatter = material.clearcoat_roughness == 0 ? Scatter::Singular : Scatter::Glossy;
            v.lobe = Lobe::Coat;
            break;
        case LobeKind::Sheen:
            v.event = EventType::Reflection, v.scatter = Scatter::Glossy, v.lobe = Lobe::Sheen;
            break;
    }
    v.material_label = material.label;
    return v;
}

bool lobe_is_delta(LobeKind lobe, const Material& material) {
    // Called per lobe at every hit: decided from the roughness alone, without building the
    // vertex (and copying its label) as lobe_vertex() does.
    switch (lobe) {
        case LobeKind::Specular:
        case LobeKind::Transmission:
            return material.roughness == 0;
        case LobeKind::Coat:
            return material.clearcoat_roughness == 0;
        default:
            return false;
    }
}

AlbedoTables AlbedoTables::compute(const Material& m) {
    AlbedoTables t;
    const float coat_alpha = m.clearcoat_roughness * m.clearcoat_roughness;
    const float alpha = m.roughness * m.roughness;
    for (int i = 0; i < kSize; ++i) {
        // Entry 0 holds the grazing limit, not cos_o = 0.5 / kSize: the top lobes' albedos keep
        // rising towards grazing (Fresnel to 1), and a table that stopped short of it left the
        // layers below more than the top let through: plastic and coated surfaces seen edge-on
        // returned up to 8 % more light than they received (tests/unit/render/stability_test).
        const float cos_o = i == 0 ? kGrazingCos : (float(i) + 0.5f) / kSize;
        auto coat_f = [](float c, int) { return fresnel_dielectric(c, kCoatIor); };
        t.coat[i] = m.clearcoat_roughness == 0 ? coat_f(cos_o, 0)
                                               : ggx_albedo<1>(coat_alpha, cos_o, coat_f)[0];
        t.sheen[i] = max_component(m.sheen_color) > 0 ? sheen_albedo(sheen_alpha(m), cos_o) : 0.0f;
        // Side 0 is seen from outside (eta = ior), side 1 from inside a solid (eta inverted).
        const std::array<float, 2> eta{m.ior, 1 / m.ior};
        auto spec_f = [&](float c, int side) {
            return dielectric_specular_scalar(m, c, eta[side]);
        };
        std::array<float, 2> e{};
        if (m.roughness == 0) {
            e = {spec_f(cos_o, 0), spec_f(cos_o, 1)};
        } else if (!no_rough_dielectric_specular(m)) {
            e = ggx_albedo<2>(alpha, cos_o, spec_f);
        }  // else 576 zeros summed, as the non-metal diffuse materials are: e stays +0
        t.specular_outside[i] = std::min(1.0f, e[0]);
        t.specular_inside[i] = std::min(1.0f, e[1]);
    }
    return t;
}

float AlbedoTables::lookup(const std::array<float, kSize>& table, float cos_o) {
    return lookup(table, locate(cos_o));
}

BsdfConstants BsdfConstants::compute(const Material& m, const AlbedoTables* tables) {
    BsdfConstants k;
    k.coat = std::clamp(m.clearcoat, 0.0f, 1.0f);
    k.metal = std::clamp(m.metallic, 0.0f, 1.0f);
    k.transmission = std::clamp(m.transmission, 0.0f, 1.0f);
    k.diffuse_transmission = std::clamp(m.diffuse_transmission, 0.0f, 1.0f);
    k.sheen_max = max_component(m.sheen_color);
    k.diffuse_transmission_average = m.diffuse_transmission_color.average();
    k.eta_entering = m.thin_walled ? 1.0f : m.ior;
    k.eta_leaving = m.thin_walled ? 1.0f : 1 / m.ior;
    for (int i = 0; i < kLobeCount; ++i) {
        k.present[i] = lobe_can_scatter(LobeKind(i), m);
        k.delta[i] = lobe_is_delta(LobeKind(i), m);
    }
    list_present(k);
    // With a zero coat factor, 1 - coat * E_coat is exactly 1 and the coat weight +0 for any
    // finite E_coat >= 0; with a zero sheen maximum, the sheen normalisation is never set and
    // E_sheen * 0 is +0; with +0 tables, E_spec is +0 by the lookup's arithmetic.
    k.flat_albedo = tables != nullptr && k.coat == 0 && finite_non_negative(tables->coat)
                    && k.sheen_max == 0 && finite_non_negative(tables->sheen)
                    && all_positive_zero(tables->specular_outside)
                    && all_positive_zero(tables->specular_inside);
    return k;
}

SurfaceBsdf::SurfaceBsdf(
    const Material& material, const AlbedoTables& tables, Rgb base_color, Vec3 wo, bool entering)
    : SurfaceBsdf(
        material, tables, every_lobe(BsdfConstants::compute(material)), base_color, wo, entering) {}

SurfaceBsdf::SurfaceBsdf(const Material& material,
                         const AlbedoTables& tables,
                         const BsdfConstants& k,
                         Rgb base_color,
                         Vec3 wo,
                         bool entering)
    : m_material(material),
      m_base(base_color),
      m_wo(Vec3{wo.x, wo.y, std::max(wo.z, 1e-6f)}),
      m_eta(entering ? k.eta_entering : k.eta_leaving),
      m_alpha(material.roughness * material.roughness),
      m_diffuse_transmission(k.diffuse_transmission),
      m_sheen_normalisation(1.0f),
      m_delta(k.delta),
      m_lobes(k.present_lobes),
      m_lobe_count(k.present_count) {
    // Built at every hit: the cost is kept to what the weights of the lobes present need. The
    // arithmetic of each weight is the same, operation for operation, with or without the
    // constants, so that the two constructors give the same bits.
    const Material& m = material;
    const float cos_o = m_wo.z;
    // Where the constants say the lookups cannot matter, zeros stand in for them: the same
    // bits below (BsdfConstants::flat_albedo), without locating cos_o or reading three tables.
    float e_coat = 0, sheen_albedo = 0, e_spec = 0;
    if (!k.flat_albedo) {
        // The tables' grazing end is kGrazingCos = the smallest m_wo.z, so the sheen
        // normalisation reads the same position as the weights.
        const AlbedoTables::Position at = AlbedoTables::locate(cos_o);
        e_coat = AlbedoTables::lookup(tables.coat, at);
        sheen_albedo = AlbedoTables::lookup(tables.sheen, at);
        const bool from_inside = !m.thin_walled && !entering;
        e_spec = AlbedoTables::lookup(
            from_inside ? tables.specular_inside : tables.specular_outside, at);
    }
    m_scale_below_coat = 1 - k.coat * e_coat;
    if (k.sheen_max > 0) {
        m_sheen_normalisation = 1 / std::max(1.0f, sheen_albedo);
    }
    const float e_sheen = sheen_albedo * k.sheen_max;
    m_scale_below_sheen = m_scale_below_coat * (1 - std::min(1.0f, e_sheen));
    m_scale_below_specular = 1 - e_spec;

    const float dielectric = m_scale_below_sheen * (1 - k.metal);
    m_diffuse_part = dielectric * (1 - k.transmission) * m_scale_below_specular;

    std::array<float, kLobeCount> w{};
    if (k.present[int(LobeKind::Coat)]) {
        w[int(LobeKind::Coat)] = k.coat * e_coat;
    }
    if (k.present[int(LobeKind::Sheen)]) {
        w[int(LobeKind::Sheen)] = m_scale_below_coat * e_sheen;
    }
    if (k.present[int(LobeKind::Specular)]) {
        w[int(LobeKind::Specular)] =
            m_scale_below_sheen * k.metal * fresnel_schlick(m_base, cos_o).average()
            + dielectric * e_spec;
    }
    if (k.present[int(LobeKind::Transmission)]) {
        // Without transmission the Fresnel term multiplies a zero weight, so it is not
        // evaluated: max(0, w) is 0 either way (for a NaN product too).
        const float fresnel_t =
            k.transmission == 0
                ? 0.0f
                : 1 - dielectric_specular_scalar(m, cos_o, m.thin_walled ? m.ior : m_eta);
        w[int(LobeKind::Transmission)] = dielectric * k.transmission * m_base.average() * fresnel_t;
    }
    if (k.present[int(LobeKind::Diffuse)]) {
        w[int(LobeKind::Diffuse)] =
            m_diffuse_part * (1 - k.diffuse_transmission) * m_base.average();
    }
    if (k.present[int(LobeKind::DiffuseTransmission)]) {
        w[int(LobeKind::DiffuseTransmission)] =
            m_diffuse_part * k.diffuse_transmission * k.diffuse_transmission_average;
    }

    // The absent lobes' weights are +0: they add nothing to the total and keep probability 0.
    if (k.present_count == 1) {
        // One lobe (a Lambertian surface, say): the total is the weight itself, and w / w is
        // exactly 1 for finite w > 0, so only an infinite weight is divided (to the same NaN).
        const int i = k.present_lobes[0];
        const float x = w[i];
        m_probability[i] = x > 0 ? (std::isinf(x) ? x / x : 1.0f) : 0.0f;
        return;
    }
    float total = 0;
    for (int j = 0; j < k.present_count; ++j) {
        total += std::max(0.0f, w[k.present_lobes[j]]);
    }
    for (int j = 0; j < k.present_count; ++j) {
        // max(0, w) / total, without dividing for the lobes of weight 0 (0 / total is 0).
        const int i = k.present_lobes[j];
        m_probability[i] = total > 0 && w[i] > 0 ? w[i] / total : 0.0f;
    }
}

bool SurfaceBsdf::choose_lobe(float u, LobeKind& lobe) const {
    float running = 0;
    int last = -1;
    for (int j = 0; j < m_lobe_count; ++j) {
        const int k = m_lobes[std::size_t(j)];
        if (m_probability[k] <= 0) {
            continue;
        }
        last = k;
        running += m_probability[k];
        if (u < running) {
            lobe = LobeKind(k);
            return true;
        }
    }
    if (last < 0) {
        return false;
    }
    lobe = LobeKind(last);  // u within rounding of 1
    return true;
}

Rgb SurfaceBsdf::specular_fresnel(float cos_h) const {
    const Material& m = m_material;
    const float metal = std::clamp(m.metallic, 0.0f, 1.0f);
    const float eta = m.thin_walled ? m.ior : m_eta;
    const Rgb dielectric = m.specular_color * (m.specular * fresnel_dielectric(cos_h, eta));
    return fresnel_schlick(m_base, cos_h) * metal + dielectric * (1 - metal);
}

float SurfaceBsdf::dielectric_fresnel(float cos_h) const {
    return dielectric_specular_scalar(m_material, cos_h,
                                      m_material.thin_walled ? m_material.ior : m_eta);
}

Rgb SurfaceBsdf::eval_specular(Vec3 wi) const {
    if (wi.z <= 0) {
        return {};
    }
    const Ggx ggx(m_alpha);
    const Vec3 h = normalize(m_wo + wi);
    const float f = ggx.d(h) * ggx.g(m_wo, wi) / (4 * m_wo.z * wi.z);
    return specular_fresnel(dot(m_wo, h)) * (f * m_scale_below_sheen);
}

Rgb SurfaceBsdf::eval_coat(Vec3 wi) const {
    if (wi.z <= 0) {
        return {};
    }
    const Material& m = m_material;
    const Ggx ggx(m.clearcoat_roughness * m.clearcoat_roughness);
    const Vec3 h = normalize(m_wo + wi);
    const float f = ggx.d(h) * ggx.g(m_wo, wi) / (4 * m_wo.z * wi.z);
    return Rgb(m.clearcoat * fresnel_dielectric(dot(m_wo, h), kCoatIor) * f);
}

Rgb SurfaceBsdf::eval_sheen(Vec3 wi) const {
    if (wi.z <= 0) {
        return {};
    }
    const Vec3 h = normalize(m_wo + wi);
    const float f = sheen_d(sheen_alpha(m_material), h.z) * sheen_v(m_wo.z, wi.z);
    return m_material.sheen_color * (f * m_scale_below_coat * m_sheen_normalisation);
}

Rgb SurfaceBsdf::eval_transmission(Vec3 wi) const {
    if (wi.z >= 0) {
        return {};
    }
    const Material& m = m_material;
    const float scale = m_scale_below_sheen * (1 - std::clamp(m.metallic, 0.0f, 1.0f))
                        * std::clamp(m.transmission, 0.0f, 1.0f);
    const Ggx ggx(m_alpha);
    if (m.thin_walled) {
        // A thin wall: the reflected direction mirrored through the surface plane.
        const Vec3 r{wi.x, wi.y, -wi.z};
        const Vec3 h = normalize(m_wo + r);
        const float f = ggx.d(h) * ggx.g(m_wo, r) / (4 * m_wo.z * r.z);
        return m_base * (scale * (1 - dielectric_fresnel(dot(m_wo, h))) * f);
    }
    // Walter et al. 2007, with the generalised half vector.
    Vec3 h = normalize(wi * m_eta + m_wo);
    if (h.z < 0) {
        h = -h;
    }
    const float cos_ih = dot(wi, h), cos_oh = dot(m_wo, h);
    if (cos_ih * wi.z <= 0 || cos_oh <= 0) {
        return {};
    }
    const float denom = cos_ih + cos_oh / m_eta;
    const float f = ggx.d(h) * (1 - dielectric_fresnel(cos_oh)) * ggx.g(m_wo, wi)
                    * std::abs(cos_ih * cos_oh / (wi.z * m_wo.z * denom * denom));
    // Radiance is compressed by eta^2 across the interface.
    return m_base * (scale * f / (m_eta * m_eta));
}

Rgb SurfaceBsdf::eval_other(LobeKind lobe, Vec3 wi) const {
    if (lobe_absent(lobe)) {
        return {};
    }
    const Material& m = m_material;
    const float dt = m_diffuse_transmission;
    switch (lobe) {
        case LobeKind::Diffuse:
            return eval_diffuse(wi);
        case LobeKind::DiffuseTransmission:
            return wi.z < 0 ? m.diffuse_transmission_color * (m_diffuse_part * dt * kInvPi) : Rgb{};
        case LobeKind::Specular:
            return eval_specular(wi);
        case LobeKind::Transmission:
            return eval_transmission(wi);
        case LobeKind::Coat:
            return eval_coat(wi);
        case LobeKind::Sheen:
            return eval_sheen(wi);
    }
    return {};
}

float SurfaceBsdf::pdf_other(LobeKind lobe, Vec3 wi) const {
    if (lobe_absent(lobe)) {
        return 0;
    }
    switch (lobe) {
        case LobeKind::Diffuse:
            return pdf_diffuse(wi);
        case LobeKind::Sheen:
            return wi.z > 0 ? wi.z * kInvPi : 0.0f;
        case LobeKind::DiffuseTransmission:
            return wi.z < 0 ? -wi.z * kInvPi : 0.0f;
        case LobeKind::Specular:
        case LobeKind::Coat: {
            if (wi.z <= 0) {
                return 0;
            }
            const float alpha = lobe == LobeKind::Coat ? m_material.clearcoat_roughness
                                                             * m_material.clearcoat_roughness
                                                       : m_alpha;
            const Ggx ggx(alpha);
            const Vec3 h = normalize(m_wo + wi);
            return ggx.pdf_visible(m_wo, h) / (4 * dot(m_wo, h));
        }
        case LobeKind::Transmission: {
            if (wi.z >= 0) {
                return 0;
            }
            const Ggx ggx(m_alpha);
            if (m_material.thin_walled) {
                const Vec3 r{wi.x, wi.y, -wi.z};
                const Vec3 h = normalize(m_wo + r);
                return ggx.pdf_visible(m_wo, h) / (4 * dot(m_wo, h));
            }
            Vec3 h = normalize(wi * m_eta + m_wo);
            if (h.z < 0) {
                h = -h;
            }
            const float cos_ih = dot(wi, h), cos_oh = dot(m_wo, h);
            if (cos_ih * wi.z <= 0 || cos_oh <= 0) {
                return 0;
            }
            const float denom = cos_ih + cos_oh / m_eta;
            return ggx.pdf_visible(m_wo, h) * std::abs(cos_ih) / (denom * denom);
        }
    }
    return 0;
}

LobeSample SurfaceBsdf::sample_diffuse(float u1, float u2) const {
    // sample() below for the diffuse lobe, with pdf() and eval() folded in: where the density
    // is positive, the lobe is present and wi.z > 0, so |wi.z| is wi.z.
    LobeSample s;
    const Vec3 wi = sample_cosine_hemisphere(u1, u2);
    s.wi = wi;
    const float pdf_wi = pdf_diffuse(wi);
    if (pdf_wi <= 0) {
        return s;
    }
    s.pdf = pdf_wi;
    s.weight = m_base * (m_diffuse_part * (1 - m_diffuse_transmission) * kInvPi)
               * (std::abs(wi.z) / pdf_wi);
    return s;
}

LobeSample SurfaceBsdf::sample(LobeKind lobe, float u1, float u2) const {
    if (lobe == LobeKind::Diffuse) {
        return sample_diffuse(u1, u2);  // never delta
    }
    LobeSample s;
    const Material& m = m_material;
    if (m_delta[int(lobe)]) {
        // Singular lobes: one direction, the weight is the reflectance or transmittance.
        s.pdf = 1;
        if (lobe == LobeKind::Specular) {
            s.wi = {-m_wo.x, -m_wo.y, m_wo.z};
            s.weight = specular_fresnel(m_wo.z) * m_scale_below_sheen;
        } else if (lobe == LobeKind::Coat) {
            s.wi = {-m_wo.x, -m_wo.y, m_wo.z};
            s.weight = Rgb(m.clearcoat * fresnel_dielectric(m_wo.z, kCoatIor));
        } else {
            const float scale = m_scale_below_sheen * (1 - std::clamp(m.metallic, 0.0f, 1.0f))
                                * std::clamp(m.transmission, 0.0f, 1.0f);
            const float t = 1 - dielectric_fresnel(m_wo.z);
            if (m.thin_walled) {
                s.wi = -m_wo;
                s.weight = m_base * (scale * t);
            } else if (refract(m_wo, Vec3{0, 0, 1}, m_eta, s.wi)) {
                s.weight = m_base * (scale * t / (m_eta * m_eta));
            } else {
                s.pdf = 0;  // total internal reflection: the specular lobe carries it all
            }
        }
        return s;
    }
    // The direction stays in registers until the end: written into s and read back in pieces,
    // it cost two store-forwarding stalls per sample.
    Vec3 wi;
    switch (lobe) {
        case LobeKind::Diffuse:
        case LobeKind::Sheen:
            wi = sample_cosine_hemisphere(u1, u2);
            break;
        case LobeKind::DiffuseTransmission: {
            const Vec3 w = sample_cosine_hemisphere(u1, u2);
            wi = {w.x, w.y, -w.z};
            break;
        }
        case LobeKind::Specular:
        case LobeKind::Coat: {
            const float alpha =
                lobe == LobeKind::Coat ? m.clearcoat_roughness * m.clearcoat_roughness : m_alpha;
            wi = reflect(m_wo, Ggx(alpha).sample_visible(m_wo, u1, u2));
            break;
        }
        case LobeKind::Transmission: {
            const Vec3 h = Ggx(m_alpha).sample_visible(m_wo, u1, u2);
            if (m.thin_walled) {
                const Vec3 r = reflect(m_wo, h);
                wi = {r.x, r.y, -r.z};
            } else if (!refract(m_wo, h, m_eta, wi)) {
                return s;
            }
            break;
        }
    }
    s.wi = wi;
    const float pdf_wi = pdf(lobe, wi);
    if (pdf_wi <= 0) {
        return s;  // pdf 0, weight black
    }
    s.pdf = pdf_wi;
    s.weight = eval(lobe, wi) * (std::abs(wi.z) / pdf_wi);
    return s;
}

}  // namespace lpe::render
