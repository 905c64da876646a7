// Reading lpe_label values and warning about labels one quoted expression label matches twice.
#include "gltf_context.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <utility>

namespace lpe::render::gltf {

namespace {

/// A number as the user would write it: 1 -> "1", 2.5 -> "2.5", the shortest exact text.
std::string decimal_text(double value) {
    if (value == 0) {
        return "0";
    }
    char text[64];
    if (std::fabs(value) < 1e15 && value == std::trunc(value)) {
        std::snprintf(text, sizeof text, "%.0f", value);
        return text;
    }
    for (int digits = 1; digits <= 17; ++digits) {
        std::snprintf(text, sizeof text, "%.*g", digits, value);
        if (std::strtod(text, nullptr) == value) {
            break;
        }
    }
    return text;
}

}  // namespace

bool read_label(LoadContext& ctx,
                const tinygltf::Value& extras,
                const std::string& where,
                std::string& label) {
    const tinygltf::Value* value = find_member(extras, "lpe_label");
    if (value == nullptr) {
        return false;
    }
    const std::string path = where + ".lpe_label";
    if (value->IsString()) {
        label = value->Get<std::string>();
    } else if (value->IsNumber()) {
        label = decimal_text(value->GetNumberAsDouble());
    } else {
        ctx.error(path, "expected a string or a number");
        return true;
    }
    // An expression quotes labels with ', so a label holding one can never be matched.
    if (label.find('\'') != std::string::npos) {
        ctx.warn(path, "the label \"" + label + "\" contains ', so no expression can match it");
    }
    return true;
}

void check_misplaced_lpe_keys(LoadContext& ctx) {
    const tinygltf::Model& model = ctx.model;
    for (std::size_t i = 0; i < model.meshes.size(); ++i) {
        const std::string where = item_path("meshes", i);
        check_lpe_keys(ctx, model.meshes[i].extras, where + ".extras", {});
        for (std::size_t p = 0; p < model.meshes[i].primitives.size(); ++p) {
            check_lpe_keys(ctx, model.meshes[i].primitives[p].extras,
                           where + "." + item_path("primitives", p) + ".extras", {});
        }
    }
    for (std::size_t i = 0; i < model.cameras.size(); ++i) {
        check_lpe_keys(ctx, model.cameras[i].extras, item_path("cameras", i) + ".extras", {});
    }
    for (std::size_t i = 0; i < model.lights.size(); ++i) {
        check_lpe_keys(ctx, model.lights[i].extras,
                       "extensions.KHR_lights_punctual." + item_path("lights", i) + ".extras", {});
    }
}

void check_label_collisions(LoadContext& ctx) {
    const Scene& scene = ctx.scene;
    // Only labels that reach vertices matter: materials that some mesh uses.
    std::set<std::string> material_labels;
    for (const Mesh& mesh : scene.meshes) {
        const std::string& label = scene.materials[static_cast<std::size_t>(mesh.material)].label;
        if (!label.empty()) {
            material_labels.insert(label);
        }
    }
    std::vector<std::pair<std::string, std::string>> owners;  // kind, label
    for (const Mesh& mesh : scene.meshes) {
        owners.emplace_back("object", mesh.object_label);
    }
    for (const PunctualLight& light : scene.lights) {
        owners.emplace_back("light", light.label);
    }

    std::set<std::pair<std::string, std::string>> reported;
    for (const auto& [kind, label] : owners) {
        if (label.size() < 2 || label[0] != 'm' || !reported.emplace(kind, label).second) {
            continue;
        }
        const std::string rest = label.substr(1);
        if (material_labels.count(rest) != 0) {
            ctx.warn("", kind + " label '" + label + "' and material label '" + rest
                             + "' are both matched by '" + label + "'");
        }
        if (rest == "coat" || rest == "sheen") {
            ctx.warn("", kind + " label '" + label + "' and the " + rest
                             + " lobe label are both matched by '" + label + "'");
        }
    }
}

}  // namespace lpe::render::gltf
