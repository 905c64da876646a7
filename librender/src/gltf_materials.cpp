// glTF materials: metallic-roughness core, the supported KHR_materials_* extensions, labels and
// lpe_light, with the glTF default for every absent field.
#include "gltf_context.h"

#include <algorithm>

namespace lpe::render::gltf {

namespace {

constexpr float kInf = 3.4e38f;

/// The glTF defaults, which differ from Material's own (base colour, metallic, roughness).
Material gltf_defaults() {
    Material m;
    m.base_color = Rgb(1.0f);
    m.metallic = 1.0f;
    m.roughness = 1.0f;
    m.specular = 1.0f;
    m.specular_color = Rgb(1.0f);
    m.ior = 1.5f;
    m.transmission = 0.0f;
    m.thin_walled = true;
    m.attenuation_color = Rgb(1.0f);
    m.attenuation_distance = 0.0f;
    m.diffuse_transmission = 0.0f;
    m.diffuse_transmission_color = Rgb(1.0f);
    m.clearcoat = 0.0f;
    m.clearcoat_roughness = 0.0f;
    m.sheen_color = Rgb(0.0f);
    m.sheen_roughness = 0.0f;
    m.emission = Rgb(0.0f);
    m.double_sided = false;
    return m;
}

using ExtensionReader = void (*)(LoadContext&,
                                 const tinygltf::Value&,
                                 const std::string&,
                                 Material&);

/// A supported material extension: its factors, its textures (ignored, with a warning) and
/// how to read it.
struct MaterialExtension {
    const char* name;
    std::vector<std::string> properties;
    std::vector<std::string> textures;
    ExtensionReader read;
};

const std::vector<MaterialExtension>& material_extensions() {
    static const std::vector<MaterialExtension> table = {
        {"KHR_materials_emissive_strength",
         {"emissiveStrength"},
         {},
         [](LoadContext& ctx, const tinygltf::Value& e, const std::string& w, Material& m) {
             float strength = 1.0f;
             read_number(ctx, e, "emissiveStrength", w, strength, 0.0f, kInf);
             m.emission *= strength;
         }},
        {"KHR_materials_specular",
         {"specularFactor", "specularColorFactor"},
         {"specularTexture", "specularColorTexture"},
         [](LoadContext& ctx, const tinygltf::Value& e, const std::string& w, Material& m) {
             read_number(ctx, e, "specularFactor", w, m.specular, 0.0f, 1.0f);
             read_rgb(ctx, e, "specularColorFactor", w, m.specular_color, 0.0f, kInf);
         }},
        {"KHR_materials_ior",
         {"ior"},
         {},
         [](LoadContext& ctx, const tinygltf::Value& e, const std::string& w, Material& m) {
             read_number(ctx, e, "ior", w, m.ior, 1.0f, kInf);
         }},
        {"KHR_materials_transmission",
         {"transmissionFactor"},
         {"transmissionTexture"},
         [](LoadContext& ctx, const tinygltf::Value& e, const std::string& w, Material& m) {
             read_number(ctx, e, "transmissionFactor", w, m.transmission, 0.0f, 1.0f);
         }},
        {"KHR_materials_volume",
         {"thicknessFactor", "attenuationDistance", "attenuationColor"},
         {"thicknessTexture"},
         [](LoadContext& ctx, const tinygltf::Value& e, const std::string& w, Material& m) {
             float thickness = 0.0f;
             read_number(ctx, e, "thicknessFactor", w, thickness, 0.0f, kInf);
             m.thin_walled = thickness <= 0.0f;
             // Absent means infinitely far, which Material spells 0 (no absorption).
             read_number(ctx, e, "attenuationDistance", w, m.attenuation_distance, 1e-30f, kInf);
             read_rgb(ctx, e, "attenuationColor", w, m.attenuation_color, 0.0f, 1.0f);
         }},
        {"KHR_materials_diffuse_transmission",
         {"diffuseTransmissionFactor", "diffuseTransmissionColorFactor"},
         {"diffuseTransmissionTexture", "diffuseTransmissionColorTexture"},
         [](LoadContext& ctx, const tinygltf::Value& e, const std::string& w, Material& m) {
             read_number(ctx, e, "diffuseTransmissionFactor", w, m.diffuse_transmission, 0.0f,
                         1.0f);
             read_rgb(ctx, e, "diffuseTransmissionColorFactor", w, m.diffuse_transmission_color,
                      0.0f, 1.0f);
         }},
        {"KHR_materials_clearcoat",
         {"clearcoatFactor", "clearcoatRoughnessFactor"},
         {"clearcoatTexture", "clearcoatRoughnessTexture", "clearcoatNormalTexture"},
         [](LoadContext& ctx, const tinygltf::Value& e, const std::string& w, Material& m) {
             read_number(ctx, e, "clearcoatFactor", w, m.clearcoat, 0.0f, 1.0f);
             read_number(ctx, e, "clearcoatRoughnessFactor", w, m.clearcoat_roughness, 0.0f, 1.0f);
         }},
        {"KHR_materials_sheen",
         {"sheenColorFactor", "sheenRoughnessFactor"},
         {"sheenColorTexture", "sheenRoughnessTexture"},
         [](LoadContext& ctx, const tinygltf::Value& e, const std::string& w, Material& m) {
             read_rgb(ctx, e, "sheenColorFactor", w, m.sheen_color, 0.0f, 1.0f);
             read_number(ctx, e, "sheenRoughnessFactor", w, m.sheen_roughness, 0.0f, 1.0f);
         }},
    };
    return table;
}

bool contains(const std::vector<std::string>& names, const std::string& name) {
    return std::find(names.begin(), names.end(), name) != names.end();
}

/// Textures are warned about once each; unknown properties (typos, mostly) get a warning and
/// the closest known name, since a misspelt factor would silently keep its default.
void check_extension_properties(LoadContext& ctx,
                                const MaterialExtension& extension,
                                const tinygltf::Value& value,
                                const std::string& where) {
    for (const std::string& key : value.Keys()) {
        if (contains(extension.textures, key)) {
            ctx.warn_once(
                std::string(extension.name) + "." + key, where + "." + key,
                std::string(extension.name) + " " + key + " is ignored (the factors are used)");
        } else if (!contains(extension.properties, key) && key != "extensions" && key != "extras") {
            std::vector<std::string> known = extension.properties;
            known.insert(known.end(), extension.textures.begin(), extension.textures.end());
            const std::string best = closest_name(key, known);
            ctx.warn(where + "." + key,
                     "unknown property of " + std::string(extension.name)
                         + (best.empty() ? "" : "; did you mean '" + best + "'?"));
        }
    }
}

void read_extensions(LoadContext& ctx,
                     const tinygltf::Material& source,
                     const std::string& where,
                     Material& m) {
    for (const MaterialExtension& extension : material_extensions()) {
        const auto it = source.extensions.find(extension.name);
        if (it == source.extensions.end()) {
            continue;
        }
        const std::string path = where + ".extensions." + extension.name;
        check_extension_properties(ctx, extension, it->second, path);
        extension.read(ctx, it->second, path, m);
    }
}

/// A colour or emission texture; -1 when absent or unusable.
int used_texture(LoadContext& ctx, const tinygltf::TextureInfo& info, const std::string& where) {
    if (info.index < 0) {
        return -1;
    }
    if (info.texCoord != 0) {
        ctx.warn_once("texCoord", where + ".texCoord",
                      "texCoord " + std::to_string(info.texCoord)
                          + " is not supported (only TEXCOORD_0); the texture is ignored");
        return -1;
    }
    return scene_texture(ctx, info.index, where);
}

void warn_ignored_texture(LoadContext& ctx, int index, const char* key, const std::string& where) {
    if (index >= 0) {
        ctx.warn_once(key, where, std::string(key) + " is ignored");
    }
}

Rgb color_factor(LoadContext& ctx, const std::vector<double>& factor, const std::string& where) {
    float c[3] = {0, 0, 0};
    for (std::size_t i = 0; i < 3; ++i) {
        c[i] = clamp_number(ctx, factor[i], item_path(where, i), 0.0f, 1.0f);
    }
    return {c[0], c[1], c[2]};
}

void read_core(LoadContext& ctx,
               const tinygltf::Material& source,
               const std::string& where,
               Material& m) {
    const tinygltf::PbrMetallicRoughness& pbr = source.pbrMetallicRoughness;
    const std::string p = where + ".pbrMetallicRoughness";
    if (pbr.baseColorFactor.size() != 4) {
        ctx.error(p + ".baseColorFactor", "expected 4 numbers");
    } else {
        m.base_color = color_factor(ctx, pbr.baseColorFactor, p + ".baseColorFactor");
    }
    m.base_color_texture = used_texture(ctx, pbr.baseColorTexture, p + ".baseColorTexture");
    m.metallic = clamp_number(ctx, pbr.metallicFactor, p + ".metallicFactor", 0.0f, 1.0f);
    m.roughness = clamp_number(ctx, pbr.roughnessFactor, p + ".roughnessFactor", 0.0f, 1.0f);
    warn_ignored_texture(ctx, pbr.metallicRoughnessTexture.index, "metallicRoughnessTexture",
                         p + ".metallicRoughnessTexture");
    warn_ignored_texture(ctx, source.normalTexture.index, "normalTexture",
                         where + ".normalTexture");
    warn_ignored_texture(ctx, source.occlusionTexture.index, "occlusionTexture",
                         where + ".occlusionTexture");

    if (source.emissiveFactor.size() == 3) {
        m.emission = color_factor(ctx, source.emissiveFactor, where + ".emissiveFactor");
    } else if (!source.emissiveFactor.empty()) {
        ctx.error(where + ".emissiveFactor", "expected 3 numbers");
    }
    m.emissive_texture = used_texture(ctx, source.emissiveTexture, where + ".emissiveTexture");
    m.double_sided = source.doubleSided;
    if (source.alphaMode == "MASK" || source.alphaMode == "BLEND") {
        ctx.warn_once("alphaMode " + source.alphaMode, where + ".alphaMode",
                      "alphaMode " + source.alphaMode + " is ignored (surfaces are opaque)");
    } else if (source.alphaMode != "OPAQUE") {
        ctx.error(where + ".alphaMode",
                  "unknown alphaMode '" + source.alphaMode + "' (expected OPAQUE, MASK or BLEND)");
    }
}

void read_extras(LoadContext& ctx,
                 const tinygltf::Value& extras,
                 const std::string& where,
                 Material& m) {
    if (!extras.IsObject()) {
        return;
    }
    check_lpe_keys(ctx, extras, where, {"lpe_label", "lpe_light"});
    if (read_label(ctx, extras, where, m.label) && (m.label == "coat" || m.label == "sheen")) {
        ctx.error(where + ".lpe_label",
                  "the material label '" + m.label + "' is reserved for the "
                      + (m.label == "coat" ? "clearcoat" : "sheen") + " lobe",
                  {"'m" + m.label + "' matches that lobe on every material; choose another label"});
    }
    if (const tinygltf::Value* light = find_member(extras, "lpe_light")) {
        // Blender writes boolean custom properties as 0 and 1.
        if (light->IsBool()) {
            m.is_light = light->Get<bool>();
        } else if (light->IsNumber()) {
            m.is_light = light->GetNumberAsDouble() != 0;
        } else {
            ctx.error(where + ".lpe_light", "expected true or false");
        }
    }
}

Material convert_material(LoadContext& ctx, const tinygltf::Material& source, std::size_t index) {
    const std::string where = item_path("materials", index);
    Material m = gltf_defaults();
    m.name = source.name.empty() ? where : source.name;
    read_core(ctx, source, where, m);
    read_extensions(ctx, source, where, m);
    read_extras(ctx, source.extras, where + ".extras", m);
    if (m.is_light && m.emission.is_black()) {
        ctx.warn(where + ".extras.lpe_light",
                 "the material is declared a light but its emission is black");
    }
    return m;
}

}  // namespace

void convert_materials(LoadContext& ctx) {
    const auto& materials = ctx.model.materials;
    for (std::size_t i = 0; i < materials.size(); ++i) {
        ctx.scene.materials.push_back(convert_material(ctx, materials[i], i));
    }
}

int default_material(LoadContext& ctx) {
    if (ctx.default_material < 0) {
        Material m = gltf_defaults();
        m.name = "default";
        ctx.default_material = static_cast<int>(ctx.scene.materials.size());
        ctx.scene.materials.push_back(std::move(m));
    }
    return ctx.default_material;
}

}  // namespace lpe::render::gltf
