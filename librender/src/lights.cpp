// Choosing lights, sampling points and directions on them, and their densities for MIS.
#include "render/lights.h"

#include <limits>

namespace lpe::render {

namespace {

constexpr std::size_t kNoTriangles = std::size_t(-1);

float spot_falloff(const PunctualLight& light, Vec3 to_point) {
    // glTF: smooth attenuation from the outer to the inner cone angle.
    const float cos_angle = dot(light.direction, to_point);
    if (cos_angle <= light.cos_outer) {
        return 0;
    }
    if (cos_angle >= light.cos_inner || light.cos_inner <= light.cos_outer) {
        return 1;
    }
    const float t = (cos_angle - light.cos_outer) / (light.cos_inner - light.cos_outer);
    return t * t;
}

}  // namespace

Vec3 direction_from_equirect(float u, float v) {
    const float phi = 2 * kPi * (u - 0.5f);
    const float theta = kPi * v;
    return {std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi)};
}

void equirect_from_direction(Vec3 d, float& u, float& v) {
    u = 0.5f + std::atan2(d.x, -d.z) / (2 * kPi);
    v = std::acos(std::clamp(d.y, -1.0f, 1.0f)) / kPi;
    u -= std::floor(u);
}

LightSampler::LightSampler(const Scene& scene, const EventTable& events)
    : m_scene(scene), m_events(events) {
    // Every emissive triangle of a light material, weighted by area and luminance.
    std::vector<float> weights;
    m_triangle_index.assign(scene.meshes.size(), kNoTriangles);
    for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
        const Mesh& mesh = scene.meshes[i];
        const Material& material = scene.materials[std::size_t(mesh.material)];
        if (!material.is_light || material.emission.is_black()) {
            continue;
        }
        m_triangle_index[i] = m_triangles.size();
        for (std::size_t t = 0; t < mesh.indices.size() / 3; ++t) {
            const Vec3 p0 = mesh.positions[mesh.indices[3 * t]];
            const Vec3 p1 = mesh.positions[mesh.indices[3 * t + 1]];
            const Vec3 p2 = mesh.positions[mesh.indices[3 * t + 2]];
            LightTriangle lt;
            lt.mesh = std::uint32_t(i), lt.triangle = std::uint32_t(t);
            lt.p0 = p0, lt.p1 = p1, lt.p2 = p2;
            const Vec3 ng = cross(p1 - p0, p2 - p0);
            lt.n = normalize(ng);
            lt.area = 0.5f * length(ng);
            lt.emission = material.emission;
            lt.textured = material.emissive_texture >= 0;
            lt.double_sided = material.double_sided;
            lt.kind = events.emission(i);
            m_triangles.push_back(lt);
            weights.push_back(lt.area * material.emission.luminance());
        }
    }
    m_has_area = !m_triangles.empty();
    if (m_has_area) {
        m_triangle_choice = Distribution1D(weights);
    }
    m_has_environment = scene.environment.present();
    if (m_has_environment && scene.environment.image) {
        const Texture& image = *scene.environment.image;
        std::vector<float> w(std::size_t(image.width) * std::size_t(image.height));
        for (int y = 0; y < image.height; ++y) {
            const float sin_theta = std::sin(kPi * (float(y) + 0.5f) / float(image.height));
            for (int x = 0; x < image.width; ++x) {
                const Rgb c = image.sample((float(x) + 0.5f) / float(image.width),
                                           (float(y) + 0.5f) / float(image.height));
                w[std::size_t(y) * std::size_t(image.width) + std::size_t(x)] =
                    c.luminance() * sin_theta;
            }
        }
        m_environment_map = Distribution2D(w, image.width, image.height);
    }
    m_choices = int(scene.lights.size()) + (m_has_area ? 1 : 0) + (m_has_environment ? 1 : 0);
    m_choice_probability = m_choices > 0 ? 1.0f / float(m_choices) : 0.0f;
    for (std::size_t t = 0; t < m_triangles.size(); ++t) {
        m_triangles[t].pdf_area =
            m_choice_probability * m_triangle_choice.probability(t) / m_triangles[t].area;
    }
}

Rgb LightSampler::emitted(std::size_t mesh, float u, float v, bool front) const {
    const Material& material = m_scene.materials[std::size_t(m_scene.meshes[mesh].material)];
    if (!front && !material.double_sided) {
        return {};
    }
    Rgb e = material.emission;
    if (material.emissive_texture >= 0) {
        e *= m_scene.textures[std::size_t(material.emissive_texture)]->sample(u, v);
    }
    return e;
}

Rgb LightSampler::environment(Vec3 d) const {
    const Environment& env = m_scene.environment;
    if (env.image) {
        float u = 0, v = 0;
        equirect_from_direction(d, u, v);
        return env.image->sample(u, v) * env.intensity;
    }
    return env.color * env.intensity;
}

float LightSampler::pdf_environment(Vec3 d) const {
    if (!m_has_environment) {
        return 0;
    }
    const float choice = m_choice_probability;
    if (!m_scene.environment.image) {
        return choice / (4 * kPi);
    }
    float u = 0, v = 0;
    equirect_from_direction(d, u, v);
    const float sin_theta = std::sin(kPi * v);
    if (sin_theta <= 0) {
        return 0;
    }
    return choice * m_environment_map.density(u, v) / (2 * kPi * kPi * sin_theta);
}

float LightSampler::pdf_area_light(
    std::size_t mesh, std::size_t triangle, Vec3 p, Vec3 y, Vec3 n_light) const {
    if (m_triangle_index[mesh] == kNoTriangles) {
        return 0;
    }
    const float area = m_triangles[m_triangle_index[mesh] + triangle].area;
    const Vec3 to_light = y - p;
    const float d2 = dot(to_light, to_light);
    const float cos_light = std::abs(dot(normalize(n_light), normalize(to_light)));
    if (area <= 0 || cos_light <= 0) {
        return 0;
    }
    // pdf_area is choice * p_triangle / area, evaluated once per triangle in this order.
    return m_triangles[m_triangle_index[mesh] + triangle].pdf_area * d2 / cos_light;
}

bool LightSampler::sample(Vec3 p, float u_choice, float u1, float u2, LightSample& out) const {
    if (m_choices == 0) {
        return false;
    }
    int choice = std::min(int(u_choice * float(m_choices)), m_choices - 1);
    const float p_choice = m_choice_probability;
    const int punctual = int(m_scene.lights.size());

    if (choice < punctual) {
        const PunctualLight& light = m_scene.lights[std::size_t(choice)];
        out.delta = true;
        out.kind = m_events.punctual(std::size_t(choice));
        out.pdf = p_choice;
        if (light.type == LightType::Directional) {
            out.wi = -light.direction;
            out.distance = std::numeric_limits<float>::infinity();
            out.radiance = light.intensity;
            return true;
        }
        const Vec3 to_light = light.position - p;
        const float d2 = dot(to_light, to_light);
        if (d2 <= 0) {
            return false;
        }
        out.distance = std::sqrt(d2);
        out.wi = to_light / out.distance;
        const float falloff = light.type == LightType::Spot ? spot_falloff(light, -out.wi) : 1.0f;
        out.radiance = light.intensity * (falloff / d2);
        return falloff > 0;
    }
    choice -= punctual;

    if (m_has_area && choice == 0) {
        // Rescale the choice variable to pick the triangle, then a uniform point on it.
        float p_triangle = 0;
        const float u_triangle =
            std::clamp(u_choice * float(m_choices) - float(punctual), 0.0f, 0.99999994f);
        const std::size_t index = m_triangle_choice.sample(u_triangle, p_triangle);
        const LightTriangle& lt = m_triangles[index];
        float b1 = 0, b2 = 0;
        sample_triangle(u1, u2, b1, b2);
        const float b0 = 1 - b1 - b2;
        const Vec3 y = lt.p0 * b0 + lt.p1 * b1 + lt.p2 * b2;
        const float area = lt.area;
        const Vec3 to_light = y - p;
        const float d2 = dot(to_light, to_light);
        if (area <= 0 || d2 <= 0) {
            return false;
        }
        out.distance = std::sqrt(d2);
        out.wi = to_light / out.distance;
        const float cos_light = dot(lt.n, -out.wi);
        if (cos_light == 0) {
            return false;
        }
        // What emitted() would return, from the triangle's copy of its material's emission: the
        // mesh and material are read (and the uvs interpolated) only for an emissive texture.
        if (!lt.textured) {
            out.radiance = cos_light > 0 || lt.double_sided ? lt.emission : Rgb{};
        } else {
            const Mesh& mesh = m_scene.meshes[lt.mesh];
            float u = 0, v = 0;
            if (!mesh.uvs.empty()) {
                const std::uint32_t i0 = mesh.indices[3 * lt.triangle],
                                    i1 = mesh.indices[3 * lt.triangle + 1],
                                    i2 = mesh.indices[3 * lt.triangle + 2];
                u = mesh.uvs[2 * i0] * b0 + mesh.uvs[2 * i1] * b1 + mesh.uvs[2 * i2] * b2;
                v = mesh.uvs[2 * i0 + 1] * b0 + mesh.uvs[2 * i1 + 1] * b1
                    + mesh.uvs[2 * i2 + 1] * b2;
            }
            out.radiance = emitted(lt.mesh, u, v, cos_light > 0);
        }
        // lt.pdf_area is p_choice * p_triangle / area, the same bits as evaluated here.
        out.pdf = lt.pdf_area * d2 / std::abs(cos_light);
        out.delta = false;
        out.kind = lt.kind;
        return !out.radiance.is_black();
    }

    // The environment.
    out.delta = false;
    out.kind = m_events.background();
    out.distance = std::numeric_limits<float>::infinity();
    if (m_scene.environment.image) {
        float u = 0, v = 0, density = 0;
        m_environment_map.sample(u1, u2, u, v, density);
        out.wi = direction_from_equirect(u, v);
    } else {
        out.wi = sample_uniform_sphere(u1, u2);
    }
    out.pdf = pdf_environment(out.wi);
    out.radiance = environment(out.wi);
    return out.pdf > 0;
}

}  // namespace lpe::render
