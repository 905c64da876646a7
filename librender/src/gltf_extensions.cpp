// Which glTF extensions and features the loader supports, and saying so for those it does not.
#include "gltf_context.h"

#include <algorithm>
#include <array>
#include <map>

namespace lpe::render::gltf {

namespace {

constexpr std::array<const char*, 9> kSupportedExtensions = {
    "KHR_lights_punctual",
    "KHR_materials_emissive_strength",
    "KHR_materials_specular",
    "KHR_materials_ior",
    "KHR_materials_transmission",
    "KHR_materials_volume",
    "KHR_materials_diffuse_transmission",
    "KHR_materials_clearcoat",
    "KHR_materials_sheen",
};

bool is_supported(const std::string& name) {
    return std::any_of(kSupportedExtensions.begin(), kSupportedExtensions.end(),
                       [&](const char* s) { return name == s; });
}

std::string supported_list() {
    std::string list;
    for (const char* name : kSupportedExtensions) {
        list += (list.empty() ? "" : ", ") + std::string(name);
    }
    return list;
}

/// Every extension the file uses, with the first place it appears, whether or not the file
/// lists it in extensionsUsed (exporters forget).
class ExtensionUses {
public:
    void add(const std::string& name, const std::string& where) { m_first.emplace(name, where); }
    void add(const tinygltf::ExtensionMap& extensions, const std::string& where) {
        for (const auto& entry : extensions) {
            add(entry.first, where + ".extensions." + entry.first);
        }
    }
    template <typename T>
    void add_all(const std::vector<T>& items, const char* array) {
        for (std::size_t i = 0; i < items.size(); ++i) {
            add(items[i].extensions, item_path(array, i));
        }
    }
    const std::map<std::string, std::string>& first() const { return m_first; }

private:
    std::map<std::string, std::string> m_first;
};

void add_material_uses(ExtensionUses& uses, const tinygltf::Model& model) {
    for (std::size_t i = 0; i < model.materials.size(); ++i) {
        const tinygltf::Material& m = model.materials[i];
        const std::string where = item_path("materials", i);
        const std::string pbr = where + ".pbrMetallicRoughness";
        uses.add(m.extensions, where);
        uses.add(m.pbrMetallicRoughness.extensions, pbr);
        uses.add(m.pbrMetallicRoughness.baseColorTexture.extensions, pbr + ".baseColorTexture");
        uses.add(m.pbrMetallicRoughness.metallicRoughnessTexture.extensions,
                 pbr + ".metallicRoughnessTexture");
        uses.add(m.emissiveTexture.extensions, where + ".emissiveTexture");
        uses.add(m.normalTexture.extensions, where + ".normalTexture");
        uses.add(m.occlusionTexture.extensions, where + ".occlusionTexture");
    }
}

ExtensionUses collect_uses(const tinygltf::Model& model) {
    ExtensionUses uses;
    for (const std::string& name : model.extensionsUsed) {
        uses.add(name, "extensionsUsed");
    }
    uses.add(model.extensions, "");
    uses.add(model.asset.extensions, "asset");
    uses.add_all(model.scenes, "scenes");
    uses.add_all(model.nodes, "nodes");
    uses.add_all(model.meshes, "meshes");
    for (std::size_t i = 0; i < model.meshes.size(); ++i) {
        for (std::size_t p = 0; p < model.meshes[i].primitives.size(); ++p) {
            uses.add(model.meshes[i].primitives[p].extensions,
                     item_path("meshes", i) + "." + item_path("primitives", p));
        }
    }
    add_material_uses(uses, model);
    uses.add_all(model.textures, "textures");
    uses.add_all(model.images, "images");
    uses.add_all(model.samplers, "samplers");
    uses.add_all(model.cameras, "cameras");
    uses.add_all(model.lights, "lights");
    uses.add_all(model.accessors, "accessors");
    uses.add_all(model.bufferViews, "bufferViews");
    uses.add_all(model.buffers, "buffers");
    return uses;
}

/// What ignoring an extension does to the render, where it is worth saying.
std::string consequence(const std::string& name) {
    if (name == "KHR_texture_transform") {
        return " (textures are read without their transform)";
    }
    if (name == "KHR_materials_pbrSpecularGlossiness") {
        return " (the metallic-roughness fallback is used)";
    }
    if (name == "KHR_materials_variants") {
        return " (every primitive keeps its default material)";
    }
    return "";
}

void check_version(LoadContext& ctx) {
    const std::string& version = ctx.model.asset.version;
    if (version.rfind("2.", 0) != 0) {
        ctx.error("asset.version", "version '" + version + "' is not glTF 2");
    }
    const std::string& min_version = ctx.model.asset.minVersion;
    if (!min_version.empty() && min_version != "2.0") {
        ctx.error("asset.minVersion",
                  "the file needs glTF " + min_version + "; this loader reads glTF 2.0");
    }
}

}  // namespace

void check_extensions_and_features(LoadContext& ctx) {
    const tinygltf::Model& model = ctx.model;
    check_version(ctx);
    for (std::size_t i = 0; i < model.extensionsRequired.size(); ++i) {
        const std::string& name = model.extensionsRequired[i];
        if (!is_supported(name)) {
            ctx.error(item_path("extensionsRequired", i),
                      "extension " + name + " is required by the file but not supported",
                      {"supported extensions: " + supported_list()});
        }
    }
    const ExtensionUses uses = collect_uses(model);
    for (const auto& [name, where] : uses.first()) {
        const bool required =
            std::find(model.extensionsRequired.begin(), model.extensionsRequired.end(), name)
            != model.extensionsRequired.end();
        if (!is_supported(name) && !required) {
            ctx.warn_once(
                "extension " + name, where,
                "extension " + name + " is not supported and is ignored" + consequence(name));
        }
    }
    if (!model.animations.empty()) {
        ctx.warn("animations", "animations are ignored (the scene is loaded as it rests)");
    }
    if (!model.skins.empty()) {
        ctx.warn("skins", "skins are ignored (skinned meshes keep their bind pose)");
    }
}

}  // namespace lpe::render::gltf
