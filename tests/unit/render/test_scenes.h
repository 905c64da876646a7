// Scenes built in code for renderer tests, so that each test states its whole setup.
#pragma once

#include "render/renderer.h"
#include "render/rng.h"
#include "render/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace lpe::render::testing {

/// A UV sphere; `inward` winds the triangles to face the centre. Flat-shaded (no normals), so
/// closed-form answers hold exactly for the polyhedron.
inline Mesh make_sphere(
    Vec3 centre, float radius, int rings, int segments, bool inward, int material) {
    Mesh m;
    m.material = material;
    for (int r = 0; r <= rings; ++r) {
        const float theta = kPi * float(r) / float(rings);
        for (int s = 0; s <= segments; ++s) {
            const float phi = 2 * kPi * float(s) / float(segments);
            m.positions.push_back(centre
                                  + Vec3{std::sin(theta) * std::cos(phi), std::cos(theta),
                                         std::sin(theta) * std::sin(phi)}
                                        * radius);
        }
    }
    auto index = [&](int r, int s) { return std::uint32_t(r * (segments + 1) + s); };
    for (int r = 0; r < rings; ++r) {
        for (int s = 0; s < segments; ++s) {
            const std::uint32_t a = index(r, s), b = index(r + 1, s), c = index(r + 1, s + 1),
                                d = index(r, s + 1);
            // Outward: counter-clockwise seen from outside.
            std::uint32_t t1[3] = {a, d, c}, t2[3] = {a, c, b};
            if (inward) {
                std::swap(t1[1], t1[2]);
                std::swap(t2[1], t2[2]);
            }
            if (r != 0) {
                m.indices.insert(m.indices.end(), t1, t1 + 3);
            }
            if (r != rings - 1) {
                m.indices.insert(m.indices.end(), t2, t2 + 3);
            }
        }
    }
    return m;
}

/// A quad with corners p, p + e1, p + e1 + e2, p + e2; the front faces along e1 x e2.
inline Mesh make_quad(Vec3 p, Vec3 e1, Vec3 e2, int material, std::string label = "") {
    Mesh m;
    m.material = material;
    m.object_label = std::move(label);
    m.positions = {p, p + e1, p + e1 + e2, p + e2};
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

/// A camera at `eye` looking at `target`, y up.
inline Camera look_at(Vec3 eye, Vec3 target, float yfov) {
    const Vec3 back = normalize(eye - target);
    const Vec3 right = normalize(cross(Vec3{0, 1, 0}, back));
    const Vec3 up = cross(back, right);
    Camera c;
    c.yfov = yfov;
    for (int i = 0; i < 3; ++i) {
        c.world_from_camera.m[i][0] = right[i];
        c.world_from_camera.m[i][1] = up[i];
        c.world_from_camera.m[i][2] = back[i];
        c.world_from_camera.m[i][3] = eye[i];
    }
    return c;
}

/// A material with every factor drawn by `pick()` (the sweeps pick the edges of each range) and
/// the IOR and thin-walled flag from `rng`: for tests that must hold for any material.
template <class Pick>
Material random_material(Rng& rng, Pick pick) {
    Material m;
    m.base_color = Rgb(pick(), pick(), pick());
    m.metallic = pick();
    m.roughness = pick();
    m.specular = pick();
    m.specular_color = Rgb(pick());
    m.ior = rng.next() < 0.5f ? 1.5f : 1.33f;
    m.transmission = pick();
    m.thin_walled = rng.next() < 0.5f;
    m.diffuse_transmission = pick();
    m.diffuse_transmission_color = Rgb(pick(), pick(), 0);
    m.clearcoat = pick();
    m.clearcoat_roughness = pick();
    m.sheen_color = Rgb(pick(), 0, 0);
    m.sheen_roughness = pick();
    return m;
}

inline Material diffuse(float albedo) {
    Material m;
    m.base_color = Rgb(albedo);
    m.metallic = 0;
    m.specular = 0;  // KHR_materials_specular 0: a pure Lambertian surface
    return m;
}

inline Material emitter(Rgb emission, bool is_light) {
    Material m = diffuse(0);
    m.emission = emission;
    m.is_light = is_light;
    return m;
}

/// A small room: diffuse walls (one labelled "red"), an area light under the ceiling labelled
/// "key", a glossy sphere, a glass sphere, a coated box, a sheen sphere, an emissive box (O)
/// and a point light; a constant environment seen through the open front.
// Inside a closed double-sided sphere of uniform emission 1 and albedo 1/2, seen from its
// centre: the light of the paths with k bounces is 2^-k, analytically.
inline Scene make_emissive_sphere() {
    Scene scene;
    Material m = diffuse(0.5f);
    m.emission = Rgb(1.0f);
    m.double_sided = true;
    scene.materials.push_back(m);
    scene.meshes.push_back(make_sphere({0, 0, 0}, 1, 24, 48, true, 0));
    scene.camera = look_at({0, 0, 0}, {0, 0, -1}, 1.0f);
    return scene;
}

inline Scene make_room() {
    Scene scene;
    scene.materials.push_back(diffuse(0.7f));  // 0 walls
    Material red = diffuse(0.6f);
    red.base_color = Rgb(0.6f, 0.1f, 0.1f);
    red.label = "red";
    scene.materials.push_back(red);                       // 1
    scene.materials.push_back(emitter(Rgb(8.0f), true));  // 2 area light
    Material gloss;
    gloss.base_color = Rgb(0.9f);
    gloss.metallic = 1;
    gloss.roughness = 0.3f;
    scene.materials.push_back(gloss);  // 3
    Material glass;
    glass.base_color = Rgb(1.0f);
    glass.transmission = 1;
    glass.roughness = 0;
    glass.thin_walled = false;
    scene.materials.push_back(glass);  // 4
    Material coat = diffuse(0.4f);
    coat.clearcoat = 1;
    coat.clearcoat_roughness = 0.1f;
    coat.label = "1";
    scene.materials.push_back(coat);  // 5
    Material sheen = diffuse(0.3f);
    sheen.sheen_color = Rgb(0.8f);
    sheen.sheen_roughness = 0.4f;
    scene.materials.push_back(sheen);                                  // 6
    scene.materials.push_back(emitter(Rgb(2.0f, 1.0f, 0.5f), false));  // 7 emissive object

    // Walls of the box [-1, 1] x [0, 2] x [-1, 1], facing inwards, open at z = +1.
    scene.meshes.push_back(make_quad({-1, 0, 1}, {2, 0, 0}, {0, 0, -2}, 0, "floor"));
    scene.meshes.push_back(make_quad({-1, 2, -1}, {2, 0, 0}, {0, 0, 2}, 0, "walls"));
    scene.meshes.push_back(make_quad({-1, 0, -1}, {2, 0, 0}, {0, 2, 0}, 0, "walls"));
    scene.meshes.push_back(make_quad({-1, 0, 1}, {0, 0, -2}, {0, 2, 0}, 1, "walls"));
    scene.meshes.push_back(make_quad({1, 0, -1}, {0, 0, 2}, {0, 2, 0}, 0, "walls"));
    scene.meshes.push_back(
        make_quad({-0.3f, 1.98f, -0.3f}, {0.6f, 0, 0}, {0, 0, 0.6f}, 2, "key"));  // faces down
    scene.meshes.push_back(make_sphere({-0.45f, 0.35f, -0.3f}, 0.35f, 12, 24, false, 3));
    scene.meshes.back().object_label = "cube";
    scene.meshes.push_back(make_sphere({0.45f, 0.3f, 0.2f}, 0.3f, 12, 24, false, 4));
    scene.meshes.push_back(make_quad({0.2f, 0.01f, -0.8f}, {0.5f, 0, 0}, {0, 0.5f, 0}, 5, "1"));
    scene.meshes.push_back(make_sphere({0.0f, 0.2f, 0.5f}, 0.2f, 10, 20, false, 6));
    scene.meshes.push_back(make_sphere({0.7f, 1.6f, -0.7f}, 0.1f, 8, 16, false, 7));
    PunctualLight fill;
    fill.position = {-0.6f, 1.5f, 0.6f};
    fill.intensity = Rgb(0.5f);
    fill.label = "fill";
    scene.lights.push_back(fill);
    scene.environment.color = Rgb(0.1f, 0.12f, 0.15f);
    scene.camera = look_at({0, 1, 3.4f}, {0, 1, 0}, 0.75f);
    return scene;
}

/// The settings the room tests share: 32x24, 8 samples, depth 8.
inline RenderSettings small_room_settings() {
    RenderSettings s;
    s.width = 32;
    s.height = 24;
    s.sample_end = 8;
    s.max_depth = 8;
    return s;
}

/// Renders make_room(); a failure fails the calling test.
inline RenderedFrame render_room(const RenderSettings& s,
                                 const std::vector<AovRequest>& aovs = {}) {
    Expected<RenderedFrame> frame = render(make_room(), s, aovs, {});
    EXPECT_TRUE(frame.has_value());
    return frame ? std::move(frame).value() : RenderedFrame{};
}

/// The mean of an AOV (index -1: the beauty) over the rendered window, and its standard error
/// estimated from the spread of the pixels (each pixel an independent estimate).
struct ImageMean {
    double mean = 0;
    double standard_error = 0;
};

inline ImageMean image_mean(const RenderedFrame& frame, int aov) {
    const std::vector<Rgb>& image = aov < 0 ? frame.beauty : frame.aovs[std::size_t(aov)];
    double sum = 0, sum2 = 0;
    std::size_t n = 0;
    for (std::size_t p = 0; p < image.size(); ++p) {
        if (!frame.done[p]) {
            continue;
        }
        const double v = double(image[p].average()) / frame.samples;
        sum += v;
        sum2 += v * v;
        ++n;
    }
    ImageMean m;
    m.mean = sum / double(n);
    const double variance =
        std::max(0.0, (sum2 / double(n) - m.mean * m.mean) * double(n) / double(n - 1));
    m.standard_error = std::sqrt(variance / double(n));
    return m;
}

}  // namespace lpe::render::testing
