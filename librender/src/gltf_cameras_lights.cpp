// KHR_lights_punctual lights placed by their nodes, and the choice of the camera to render.
#include "gltf_context.h"

#include <algorithm>
#include <cmath>

namespace lpe::render::gltf {

namespace {

std::string light_path(int light) {
    return "extensions.KHR_lights_punctual." + item_path("lights", static_cast<std::size_t>(light));
}

/// Cone angles in radians, kept where glTF allows them: 0 <= inner < outer <= pi / 2.
void read_spot_cone(LoadContext& ctx,
                    const tinygltf::SpotLight& spot,
                    const std::string& where,
                    PunctualLight& light) {
    const float outer =
        clamp_number(ctx, spot.outerConeAngle, where + ".outerConeAngle", 1e-6f, kPi / 2);
    const float inner =
        clamp_number(ctx, spot.innerConeAngle, where + ".innerConeAngle", 0.0f, outer);
    light.cos_inner = std::cos(inner);
    light.cos_outer = std::cos(outer);
}

bool read_light(LoadContext& ctx, const NodeInstance& instance, PunctualLight& light) {
    const tinygltf::Light& source = ctx.model.lights[static_cast<std::size_t>(instance.index)];
    const std::string where = light_path(instance.index);
    if (source.type == "point") {
        light.type = LightType::Point;
    } else if (source.type == "spot") {
        light.type = LightType::Spot;
        read_spot_cone(ctx, source.spot, where + ".spot", light);
    } else if (source.type == "directional") {
        light.type = LightType::Directional;
    } else {
        ctx.warn_once("light type " + source.type, where + ".type",
                      "lights of type '" + source.type + "' are not supported and are skipped");
        return false;
    }

    Rgb color(1.0f);
    if (source.color.size() == 3) {
        color = Rgb(clamp_number(ctx, source.color[0], where + ".color[0]", 0.0f, 1.0f),
                    clamp_number(ctx, source.color[1], where + ".color[1]", 0.0f, 1.0f),
                    clamp_number(ctx, source.color[2], where + ".color[2]", 0.0f, 1.0f));
    } else if (!source.color.empty()) {
        ctx.error(where + ".color", "expected 3 numbers");
        return false;
    }
    // glTF's candela (point, spot) and lux (directional) are W/sr and W/m^2 in scene-linear
    // units: no conversion.
    light.intensity =
        color * clamp_number(ctx, source.intensity, where + ".intensity", 0.0f, 3.4e38f);
    if (source.range > 0) {
        ctx.warn_once("light range", where + ".range",
                      "light range is ignored (lights fall off with the inverse square law)");
    }

    const Transform& world = instance.world_from_local;
    light.position = world.point({0, 0, 0});
    light.direction = normalize(world.vector({0, 0, -1}));
    light.label = instance.label;
    return true;
}

/// The name a user knows a camera by: its node's, else the camera's own.
std::string camera_name(const LoadContext& ctx, const NodeInstance& instance) {
    const std::string& node = ctx.model.nodes[static_cast<std::size_t>(instance.node)].name;
    const std::string& camera = ctx.model.cameras[static_cast<std::size_t>(instance.index)].name;
    return !node.empty()     ? node
           : !camera.empty() ? camera
                             : item_path("nodes", static_cast<std::size_t>(instance.node));
}

void report_no_camera(LoadContext& ctx, int scene) {
    std::string note;
    if (!ctx.model.cameras.empty()) {
        note = "the file defines " + std::to_string(ctx.model.cameras.size())
               + " camera(s), but no node of "
               + (scene >= 0 ? item_path("scenes", static_cast<std::size_t>(scene))
                             : std::string("the file"))
               + " uses one";
    } else {
        note = "add a perspective camera to the scene and export it (Blender: Include > Cameras)";
    }
    ctx.error("", "the scene has no camera", {note});
}

void report_unknown_camera(LoadContext& ctx,
                           const std::vector<NodeInstance>& instances,
                           const std::string& wanted) {
    std::vector<std::string> names;
    const auto add = [&](const std::string& name) {
        if (!name.empty() && std::find(names.begin(), names.end(), name) == names.end()) {
            names.push_back(name);
        }
    };
    for (const NodeInstance& instance : instances) {
        add(ctx.model.nodes[static_cast<std::size_t>(instance.node)].name);
        add(ctx.model.cameras[static_cast<std::size_t>(instance.index)].name);
    }
    std::vector<std::string> notes = did_you_mean(wanted, names);
    std::string list;
    for (const std::string& name : names) {
        list += (list.empty() ? "'" : ", '") + name + "'";
    }
    notes.push_back(names.empty() ? "the scene's cameras have no names"
                                  : "the cameras are: " + list);
    ctx.error("", "no camera named '" + wanted + "'", notes, ErrorKind::UnknownName);
}

}  // namespace

void place_lights(LoadContext& ctx, const std::vector<NodeInstance>& instances) {
    for (const NodeInstance& instance : instances) {
        PunctualLight light;
        if (read_light(ctx, instance, light)) {
            ctx.scene.lights.push_back(std::move(light));
        }
    }
}

void choose_camera(LoadContext& ctx,
                   const std::vector<NodeInstance>& instances,
                   const LoadOptions& options,
                   int scene) {
    if (instances.empty()) {
        report_no_camera(ctx, scene);
        return;
    }
    const NodeInstance* chosen = &instances.front();
    if (!options.camera.empty()) {
        const auto named =
            std::find_if(instances.begin(), instances.end(), [&](const NodeInstance& i) {
                return ctx.model.nodes[static_cast<std::size_t>(i.node)].name == options.camera
                       || ctx.model.cameras[static_cast<std::size_t>(i.index)].name
                              == options.camera;
            });
        if (named == instances.end()) {
            report_unknown_camera(ctx, instances, options.camera);
            return;
        }
        chosen = &*named;
    }

    const tinygltf::Camera& camera = ctx.model.cameras[static_cast<std::size_t>(chosen->index)];
    const std::string where = item_path("cameras", static_cast<std::size_t>(chosen->index));
    const std::string name = camera_name(ctx, *chosen);
    if (camera.type == "orthographic") {
        ctx.error(where, "camera '" + name + "' is orthographic; only perspective cameras are "
                                            "supported");
        return;
    }
    if (camera.type != "perspective") {
        ctx.error(where + ".type", "unknown camera type '" + camera.type + "'");
        return;
    }
    const double yfov = camera.perspective.yfov;
    if (!(yfov > 0 && yfov < kPi)) {
        ctx.error(where + ".perspective.yfov",
                  "yfov " + std::to_string(yfov) + " is not an angle in (0, pi) radians");
        return;
    }
    ctx.scene.camera.world_from_camera = chosen->world_from_local;
    ctx.scene.camera.yfov = static_cast<float>(yfov);
    ctx.scene.camera.name = name;
}

}  // namespace lpe::render::gltf
