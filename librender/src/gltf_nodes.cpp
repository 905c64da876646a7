// The node hierarchy: local transforms (matrix or TRS), the traversal of the chosen scene, and
// what each node refers to (mesh, camera, light) in world space with its inherited label.
#include "gltf_context.h"

#include <cmath>

namespace lpe::render::gltf {

namespace {

Transform from_column_major(const std::vector<double>& m) {
    Transform t;
    for (int row = 0; row < 4; ++row) {
        for (int col = 0; col < 4; ++col) {
            t.m[row][col] = static_cast<float>(m[static_cast<std::size_t>(col * 4 + row)]);
        }
    }
    return t;
}

/// T * R * S, the order glTF defines. The quaternion is normalised first: exporters write
/// unit quaternions rounded to a few digits.
Transform from_trs(const std::vector<double>& t,
                   const std::vector<double>& r,
                   const std::vector<double>& s) {
    double x = 0, y = 0, z = 0, w = 1;
    if (r.size() == 4) {
        const double n = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
        x = r[0] / n, y = r[1] / n, z = r[2] / n, w = r[3] / n;
    }
    const double rotation[3][3] = {
        {1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
        {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
        {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)},
    };
    Transform m;
    for (int row = 0; row < 3; ++row) {
        for (int col = 0; col < 3; ++col) {
            const double scale = s.size() == 3 ? s[static_cast<std::size_t>(col)] : 1.0;
            m.m[row][col] = static_cast<float>(rotation[row][col] * scale);
        }
        m.m[row][3] = t.size() == 3 ? static_cast<float>(t[static_cast<std::size_t>(row)]) : 0.0f;
    }
    return m;
}

bool check_length(LoadContext& ctx,
                  const std::vector<double>& values,
                  std::size_t length,
                  const std::string& where) {
    if (!values.empty() && values.size() != length) {
        ctx.error(where, "expected " + std::to_string(length) + " numbers, found "
                             + std::to_string(values.size()));
        return false;
    }
    return true;
}

/// The node's local transform; identity after an error.
Transform local_transform(LoadContext& ctx, const tinygltf::Node& node, const std::string& where) {
    if (!node.matrix.empty()) {
        if (!check_length(ctx, node.matrix, 16, where + ".matrix")) {
            return {};
        }
        if (!node.translation.empty() || !node.rotation.empty() || !node.scale.empty()) {
            ctx.warn_once("matrix and TRS", where,
                          "the node has both a matrix and translation/rotation/scale; the "
                          "matrix is used");
        }
        return from_column_major(node.matrix);
    }
    if (!check_length(ctx, node.translation, 3, where + ".translation")
        || !check_length(ctx, node.rotation, 4, where + ".rotation")
        || !check_length(ctx, node.scale, 3, where + ".scale")) {
        return {};
    }
    if (node.rotation.size() == 4) {
        const auto& r = node.rotation;
        if (r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3] < 1e-12) {
            ctx.error(where + ".rotation", "the quaternion is zero, not a rotation");
            return {};
        }
    }
    return from_trs(node.translation, node.rotation, node.scale);
}

bool valid_index(
    LoadContext& ctx, int index, std::size_t count, const std::string& where, const char* array) {
    if (index < 0 || static_cast<std::size_t>(index) >= count) {
        ctx.error(where, std::string(array) + " " + std::to_string(index)
                             + " does not exist (the file has " + std::to_string(count) + ")");
        return false;
    }
    return true;
}

/// The KHR_lights_punctual light the node places, or -1.
int node_light(LoadContext& ctx, const tinygltf::Node& node, const std::string& where) {
    const auto it = node.extensions.find("KHR_lights_punctual");
    if (it == node.extensions.end()) {
        return -1;
    }
    const std::string path = where + ".extensions.KHR_lights_punctual.light";
    const tinygltf::Value* light = find_member(it->second, "light");
    if (light == nullptr || !light->IsNumber()
        || light->GetNumberAsDouble() != std::trunc(light->GetNumberAsDouble())) {
        ctx.error(path, "expected the index of a light");
        return -1;
    }
    const double index = light->GetNumberAsDouble();
    const int light_index = index >= 0 && index < 1e9 ? static_cast<int>(index) : -1;
    return valid_index(ctx, light_index, ctx.model.lights.size(), path, "light") ? light_index : -1;
}

/// A node waiting to be visited, with what it inherits.
struct Pending {
    int node = -1;
    Transform world_from_parent;
    std::string label;
};

void visit_node(LoadContext& ctx,
                const Pending& pending,
                SceneGraph& graph,
                std::vector<Pending>& stack) {
    const tinygltf::Model& model = ctx.model;
    const tinygltf::Node& node = model.nodes[static_cast<std::size_t>(pending.node)];
    const std::string where = item_path("nodes", static_cast<std::size_t>(pending.node));

    NodeInstance instance;
    instance.node = pending.node;
    instance.world_from_local = pending.world_from_parent * local_transform(ctx, node, where);
    instance.label = pending.label;
    if (node.extras.IsObject()) {
        check_lpe_keys(ctx, node.extras, where + ".extras", {"lpe_label"});
        read_label(ctx, node.extras, where + ".extras", instance.label);
    }

    if (node.mesh >= 0
        && valid_index(ctx, node.mesh, model.meshes.size(), where + ".mesh", "mesh")) {
        graph.meshes.push_back(instance);
        graph.meshes.back().index = node.mesh;
    }
    if (node.camera >= 0
        && valid_index(ctx, node.camera, model.cameras.size(), where + ".camera", "camera")) {
        graph.cameras.push_back(instance);
        graph.cameras.back().index = node.camera;
    }
    if (const int light = node_light(ctx, node, where); light >= 0) {
        graph.lights.push_back(instance);
        graph.lights.back().index = light;
    }
    // Children go on the stack last-first, so that they are visited in file order.
    for (std::size_t i = node.children.size(); i-- > 0;) {
        const int child = node.children[i];
        if (valid_index(ctx, child, model.nodes.size(), where + "." + item_path("children", i),
                        "node")) {
            stack.push_back({child, instance.world_from_local, instance.label});
        }
    }
}

/// The root nodes of the scene to render, and which scene that is (-1: the file has none).
std::vector<int> scene_roots(LoadContext& ctx, int& scene) {
    const tinygltf::Model& model = ctx.model;
    scene = model.defaultScene >= 0 ? model.defaultScene : (model.scenes.empty() ? -1 : 0);
    if (scene < 0) {
        // No scenes: every node that is nobody's child is a root.
        std::vector<char> is_child(model.nodes.size(), 0);
        for (const tinygltf::Node& node : model.nodes) {
            for (int child : node.children) {
                if (child >= 0 && static_cast<std::size_t>(child) < is_child.size()) {
                    is_child[static_cast<std::size_t>(child)] = 1;
                }
            }
        }
        std::vector<int> roots;
        for (std::size_t i = 0; i < model.nodes.size(); ++i) {
            if (!is_child[i]) {
                roots.push_back(static_cast<int>(i));
            }
        }
        return roots;
    }
    if (!valid_index(ctx, scene, model.scenes.size(), "scene", "scene")) {
        scene = -1;
        return {};
    }
    std::vector<int> roots;
    const auto& nodes = model.scenes[static_cast<std::size_t>(scene)].nodes;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        const std::string where =
            item_path("scenes", static_cast<std::size_t>(scene)) + "." + item_path("nodes", i);
        if (valid_index(ctx, nodes[i], model.nodes.size(), where, "node")) {
            roots.push_back(nodes[i]);
        }
    }
    return roots;
}

}  // namespace

SceneGraph traverse_scene(LoadContext& ctx) {
    SceneGraph graph;
    const std::vector<int> roots = scene_roots(ctx, graph.scene);

    // An explicit stack, not recursion: a deep hierarchy must not overflow the call stack.
    std::vector<Pending> stack;
    for (std::size_t i = roots.size(); i-- > 0;) {
        stack.push_back({roots[i], Transform{}, std::string()});
    }
    std::vector<char> visited(ctx.model.nodes.size(), 0);
    while (!stack.empty()) {
        const Pending pending = std::move(stack.back());
        stack.pop_back();
        char& seen = visited[static_cast<std::size_t>(pending.node)];
        if (seen) {
            ctx.error(item_path("nodes", static_cast<std::size_t>(pending.node)),
                      "the node is reached twice; glTF nodes must form trees (one parent each, "
                      "no cycles)");
            continue;
        }
        seen = 1;
        visit_node(ctx, pending, graph, stack);
    }
    return graph;
}

}  // namespace lpe::render::gltf
