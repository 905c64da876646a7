// The environment (B events) declared in extras: lpe_environment with a constant colour or an
// equirectangular image, times an intensity.
#include "gltf_context.h"
#include "texture_io.h"

#include <filesystem>

namespace lpe::render::gltf {

namespace {

const std::vector<std::string> kEnvironmentKeys = {"color", "image", "intensity"};

std::shared_ptr<Texture> read_image(LoadContext& ctx,
                                    const tinygltf::Value& image,
                                    const std::string& where) {
    if (!image.IsString() || image.Get<std::string>().empty()) {
        ctx.error(where, "expected the path of an image file, relative to the glTF file");
        return nullptr;
    }
    const std::filesystem::path relative(image.Get<std::string>());
    const std::string path = relative.is_absolute() || ctx.base_dir.empty()
                                 ? relative.string()
                                 : (std::filesystem::path(ctx.base_dir) / relative).string();
    // Float files (.exr, .hdr) are read as they are; 8- and 16-bit ones are sRGB-encoded.
    auto texture = read_texture_file(path, ColorEncoding::Srgb);
    if (!texture) {
        ctx.error(where, texture.errors().front().message);
        return nullptr;
    }
    return std::move(texture).value();
}

void read_environment_value(LoadContext& ctx,
                            const tinygltf::Value& value,
                            const std::string& where) {
    if (!value.IsObject()) {
        ctx.error(where, "expected an object such as {\"color\": [r, g, b], \"intensity\": 1}");
        return;
    }
    for (const std::string& key : value.Keys()) {
        if (std::find(kEnvironmentKeys.begin(), kEnvironmentKeys.end(), key)
            == kEnvironmentKeys.end()) {
            ctx.error(where, "unknown key '" + key + "' (accepted: color, image, intensity)",
                      did_you_mean(key, kEnvironmentKeys), ErrorKind::UnknownName);
        }
    }
    Environment environment;
    read_rgb(ctx, value, "color", where, environment.color, 0.0f, 3.4e38f);
    read_number(ctx, value, "intensity", where, environment.intensity, 0.0f, 3.4e38f);
    if (const tinygltf::Value* image = find_member(value, "image")) {
        environment.image = read_image(ctx, *image, where + ".image");
        if (find_member(value, "color") != nullptr) {
            ctx.warn(where + ".color", "the color is ignored when an image is given");
        }
    } else if (find_member(value, "color") == nullptr) {
        ctx.warn(where, "neither a color nor an image is given; the background is black");
    }
    ctx.scene.environment = std::move(environment);
}

}  // namespace

void read_environment(LoadContext& ctx, int scene) {
    struct Place {
        const tinygltf::Value* extras;
        std::string where;
    };
    std::vector<Place> places;
    if (scene >= 0) {
        places.push_back({&ctx.model.scenes[static_cast<std::size_t>(scene)].extras,
                          item_path("scenes", static_cast<std::size_t>(scene)) + ".extras"});
    }
    places.push_back({&ctx.model.extras, "extras"});
    places.push_back({&ctx.model.asset.extras, "asset.extras"});

    const tinygltf::Value* chosen = nullptr;
    std::string chosen_where;
    for (const Place& place : places) {
        check_lpe_keys(ctx, *place.extras, place.where, {"lpe_environment"});
        const tinygltf::Value* value = find_member(*place.extras, "lpe_environment");
        if (value == nullptr) {
            continue;
        }
        const std::string where = place.where + ".lpe_environment";
        if (chosen == nullptr) {
            chosen = value;
            chosen_where = where;
        } else {
            ctx.warn(where, "ignored: " + chosen_where + " comes first");
        }
    }
    if (chosen != nullptr) {
        read_environment_value(ctx, *chosen, chosen_where);
    }
}

}  // namespace lpe::render::gltf
