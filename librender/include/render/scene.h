// The renderer's scene: triangle meshes in world space, materials reduced to the lobes the
// expressions can see, lights, the environment and the camera. Built by load_gltf(); immutable
// while rendering and shared by every thread.
#pragma once

#include "render/math.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace lpe::render {

/// An RGB(A) image in scene-linear values, rows top to bottom, sampled with repeat wrapping.
struct Texture {
    int width = 0;
    int height = 0;
    int channels = 0;           ///< 3 or 4
    std::vector<float> texels;  ///< width * height * channels, linear (sRGB files are decoded)
    std::string path;           ///< where it came from, for messages

    /// Bilinear lookup at (u, v), glTF convention: v = 0 is the top row.
    Rgb sample(float u, float v) const;
    float alpha(float u, float v) const;
};

/// A metallic-roughness material with the glTF extensions the renderer supports, each part
/// becoming one lobe with its own light path event (see lobe.h).
struct Material {
    std::string name;
    std::string label;  ///< extras.lpe_label, matched as 'm<label>'

    Rgb base_color{0.8f};
    int base_color_texture = -1;  ///< index into Scene::textures
    float metallic = 0.0f;
    float roughness = 0.5f;    ///< perceptual; alpha = roughness^2
    float specular = 1.0f;     ///< KHR_materials_specular specularFactor
    Rgb specular_color{1.0f};  ///< KHR_materials_specular specularColorFactor
    float ior = 1.5f;          ///< KHR_materials_ior

    float transmission = 0.0f;          ///< KHR_materials_transmission
    bool thin_walled = true;            ///< no KHR_materials_volume thickness: a thin wall
    Rgb attenuation_color{1.0f};        ///< KHR_materials_volume
    float attenuation_distance = 0.0f;  ///< 0 = no absorption

    float diffuse_transmission = 0.0f;  ///< KHR_materials_diffuse_transmission
    Rgb diffuse_transmission_color{1.0f};

    float clearcoat = 0.0f;  ///< KHR_materials_clearcoat
    float clearcoat_roughness = 0.0f;

    Rgb sheen_color{0.0f};  ///< KHR_materials_sheen
    float sheen_roughness = 0.0f;

    Rgb emission{0.0f};  ///< emissiveFactor * emissive_strength
    int emissive_texture = -1;
    bool is_light = false;      ///< extras.lpe_light: emission is an L event, sampled as a light
    bool double_sided = false;  ///< emission leaves the front face only unless double-sided
};

/// One triangle list in world space with one material and one object label.
struct Mesh {
    std::string name;
    std::string object_label;  ///< the node's (or nearest ancestor's) extras.lpe_label
    int material = 0;
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;           ///< per vertex; empty means flat shading
    std::vector<float> uvs;              ///< 2 per vertex, may be empty
    std::vector<std::uint32_t> indices;  ///< 3 per triangle
};

enum class LightType { Point, Spot, Directional };

/// A KHR_lights_punctual light: a delta light, never hit by rays.
struct PunctualLight {
    LightType type = LightType::Point;
    std::string label;
    Vec3 position;
    Vec3 direction{0, 0, -1};  ///< where the light shines (spot, directional)
    Rgb intensity{1.0f};       ///< color * intensity: W/sr (point, spot) or W/m^2 (directional)
    float cos_inner = 1.0f;    ///< spot cone, cosines of the inner and outer angles
    float cos_outer = 0.0f;
};

/// The background: a constant colour or an equirectangular image times an intensity.
struct Environment {
    Rgb color{0.0f};
    std::shared_ptr<Texture> image;  ///< null for a constant environment
    float intensity = 1.0f;
    bool present() const { return image != nullptr || !color.is_black(); }
};

struct Camera {
    Transform world_from_camera;  ///< glTF camera: looks down -z, y up
    float yfov = 0.8f;            ///< radians
    std::string name;
};

struct Scene {
    std::vector<Mesh> meshes;
    std::vector<Material> materials;
    std::vector<std::shared_ptr<Texture>> textures;
    std::vector<PunctualLight> lights;
    Environment environment;
    Camera camera;
    std::string source;  ///< the file it was loaded from
};

}  // namespace lpe::render
