// Mesh primitives: decoding triangle lists once per glTF mesh, then flattening every instance
// to world space.
#include "gltf_accessors.h"
#include "gltf_context.h"

#include <cmath>
#include <map>

namespace lpe::render::gltf {

namespace {

/// A primitive's triangles in the mesh's own space, decoded once however often it is used.
struct LocalPrimitive {
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;
    std::vector<float> uvs;
    std::vector<std::uint32_t> indices;
    int material = -1;
};

const char* mode_name(int mode) {
    switch (mode) {
        case TINYGLTF_MODE_POINTS:
            return "POINTS";
        case TINYGLTF_MODE_LINE:
            return "LINES";
        case TINYGLTF_MODE_LINE_LOOP:
            return "LINE_LOOP";
        case TINYGLTF_MODE_LINE_STRIP:
            return "LINE_STRIP";
        case TINYGLTF_MODE_TRIANGLE_STRIP:
            return "TRIANGLE_STRIP";
        case TINYGLTF_MODE_TRIANGLE_FAN:
            return "TRIANGLE_FAN";
        default:
            return "unknown";
    }
}

std::vector<Vec3> to_vec3(const std::vector<float>& v) {
    std::vector<Vec3> out(v.size() / 3);
    for (std::size_t i = 0; i < out.size(); ++i) {
        out[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
    }
    return out;
}

bool all_finite(const std::vector<float>& values) {
    for (float v : values) {
        if (!std::isfinite(v)) {
            return false;
        }
    }
    return true;
}

/// Reads a float VEC3 attribute with one element per vertex.
bool read_vec3_attribute(LoadContext& ctx,
                         int accessor,
                         const std::string& where,
                         std::size_t vertices,
                         std::vector<float>& out) {
    const AccessorFormat format{TINYGLTF_TYPE_VEC3, {TINYGLTF_COMPONENT_TYPE_FLOAT}, false};
    std::size_t count = 0;
    if (!read_float_accessor(ctx, accessor, where, format, out, count)) {
        return false;
    }
    if (vertices != static_cast<std::size_t>(-1) && count != vertices) {
        ctx.error(where, std::to_string(count) + " elements, but POSITION has "
                             + std::to_string(vertices));
        return false;
    }
    return true;
}

bool read_uvs(LoadContext& ctx,
              int accessor,
              const std::string& where,
              std::size_t vertices,
              std::vector<float>& out) {
    const AccessorFormat format{
        TINYGLTF_TYPE_VEC2,
        {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
         TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
        true};
    std::size_t count = 0;
    if (!read_float_accessor(ctx, accessor, where, format, out, count)) {
        return false;
    }
    if (count != vertices) {
        ctx.error(where, std::to_string(count) + " elements, but POSITION has "
                             + std::to_string(vertices));
        return false;
    }
    return true;
}

/// The triangle indices, validated against the vertex count; 0..n-1 without an index accessor.
bool read_triangles(LoadContext& ctx,
                    const tinygltf::Primitive& primitive,
                    const std::string& where,
                    std::size_t vertices,
                    std::vector<std::uint32_t>& out) {
    if (primitive.indices < 0) {
        if (vertices % 3 != 0) {
            ctx.error(where + ".attributes.POSITION",
                      std::to_string(vertices) + " vertices is not a whole number of triangles");
            return false;
        }
        out.resize(vertices);
        for (std::size_t i = 0; i < vertices; ++i) {
            out[i] = static_cast<std::uint32_t>(i);
        }
        return true;
    }
    const std::string path = where + ".indices";
    if (!read_index_accessor(ctx, primitive.indices, path, out)) {
        return false;
    }
    if (out.size() % 3 != 0) {
        ctx.error(path, std::to_string(out.size()) + " indices is not a whole number of triangles");
        return false;
    }
    for (std::uint32_t index : out) {
        if (index >= vertices) {
            ctx.error(path, "index " + std::to_string(index) + " is out of range ("
                                + std::to_string(vertices) + " vertices)");
            return false;
        }
    }
    return true;
}

/// Says once about each attribute the renderer has no use for and a user would miss.
void warn_ignored_attributes(LoadContext& ctx,
                             const tinygltf::Primitive& primitive,
                             const std::string& where) {
    for (const auto& [name, accessor] : primitive.attributes) {
        (void)accessor;
        if (name.rfind("COLOR_", 0) == 0) {
            ctx.warn_once("vertex colours", where + ".attributes." + name,
                          "vertex colours (" + name + ") are ignored");
        }
    }
    if (!primitive.targets.empty()) {
        ctx.warn_once("morph targets", where + ".targets", "morph targets are ignored");
    }
}

bool decode_attributes(LoadContext& ctx,
                       const tinygltf::Primitive& primitive,
                       const std::string& where,
                       LocalPrimitive& out) {
    std::vector<float> values;
    const std::string attributes = where + ".attributes.";
    if (!read_vec3_attribute(ctx, primitive.attributes.at("POSITION"), attributes + "POSITION",
                             static_cast<std::size_t>(-1), values)) {
        return false;
    }
    if (!all_finite(values)) {
        ctx.error(attributes + "POSITION", "a position is not a finite number");
        return false;
    }
    out.positions = to_vec3(values);
    const std::size_t vertices = out.positions.size();

    if (const auto it = primitive.attributes.find("NORMAL"); it != primitive.attributes.end()) {
        if (!read_vec3_attribute(ctx, it->second, attributes + "NORMAL", vertices, values)) {
            return false;
        }
        if (all_finite(values)) {
            out.normals = to_vec3(values);
        } else {
            ctx.warn(attributes + "NORMAL", "a normal is not finite; the primitive is shaded flat");
        }
    }
    if (const auto it = primitive.attributes.find("TEXCOORD_0"); it != primitive.attributes.end()) {
        if (!read_uvs(ctx, it->second, attributes + "TEXCOORD_0", vertices, out.uvs)) {
            return false;
        }
    }
    return read_triangles(ctx, primitive, where, vertices, out.indices);
}

/// Decodes one primitive; false when it is skipped (with a warning) or broken (with an error).
bool decode_primitive(LoadContext& ctx,
                      const tinygltf::Primitive& primitive,
                      const std::string& where,
                      LocalPrimitive& out) {
    if (primitive.mode != TINYGLTF_MODE_TRIANGLES && primitive.mode != -1) {
        ctx.warn_once(std::string("mode ") + mode_name(primitive.mode), where + ".mode",
                      std::string("primitives of mode ") + mode_name(primitive.mode) + " ("
                          + std::to_string(primitive.mode) + ") are not supported and are skipped");
        return false;
    }
    warn_ignored_attributes(ctx, primitive, where);
    if (primitive.attributes.count("POSITION") == 0) {
        ctx.warn(where + ".attributes", "the primitive has no POSITION and is skipped");
        return false;
    }
    if (primitive.material >= 0) {
        if (static_cast<std::size_t>(primitive.material) >= ctx.model.materials.size()) {
            ctx.error(where + ".material", "material " + std::to_string(primitive.material)
                                               + " does not exist (the file has "
                                               + std::to_string(ctx.model.materials.size()) + ")");
            return false;
        }
        out.material = primitive.material;
    } else {
        out.material = default_material(ctx);
    }
    if (!decode_attributes(ctx, primitive, where, out)) {
        return false;
    }
    const Material& material = ctx.scene.materials[static_cast<std::size_t>(out.material)];
    if (out.uvs.empty() && (material.base_color_texture >= 0 || material.emissive_texture >= 0)) {
        ctx.warn_once("no TEXCOORD_0", where + ".attributes",
                      "the primitive's material has textures but the primitive has no "
                      "TEXCOORD_0; the textures are read at (0, 0)");
    }
    return true;
}

std::vector<LocalPrimitive> decode_mesh(LoadContext& ctx, int mesh_index) {
    const tinygltf::Mesh& mesh = ctx.model.meshes[static_cast<std::size_t>(mesh_index)];
    std::vector<LocalPrimitive> primitives;
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
        const std::string where = item_path("meshes", static_cast<std::size_t>(mesh_index)) + "."
                                  + item_path("primitives", p);
        LocalPrimitive primitive;
        if (decode_primitive(ctx, mesh.primitives[p], where, primitive)) {
            primitives.push_back(std::move(primitive));
        }
    }
    return primitives;
}

float determinant3(const Transform& t) {
    const auto& m = t.m;
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
           - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
           + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

Mesh instantiate(const LocalPrimitive& local, const NodeInstance& instance, std::string name) {
    const Transform& world = instance.world_from_local;
    Mesh mesh;
    mesh.name = std::move(name);
    mesh.object_label = instance.label;
    mesh.material = local.material;
    mesh.positions.reserve(local.positions.size());
    for (const Vec3& p : local.positions) {
        mesh.positions.push_back(world.point(p));
    }
    mesh.normals.reserve(local.normals.size());
    for (const Vec3& n : local.normals) {
        mesh.normals.push_back(world.normal(n));
    }
    mesh.uvs = local.uvs;
    mesh.indices = local.indices;
    // A mirroring transform turns counter-clockwise triangles clockwise; glTF says the
    // determinant decides the winding, so swap two corners to keep front faces in front.
    if (determinant3(world) < 0) {
        for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
            std::swap(mesh.indices[i + 1], mesh.indices[i + 2]);
        }
    }
    return mesh;
}

}  // namespace

void flatten_meshes(LoadContext& ctx, const std::vector<NodeInstance>& instances) {
    std::map<int, std::vector<LocalPrimitive>> decoded;
    for (const NodeInstance& instance : instances) {
        auto it = decoded.find(instance.index);
        if (it == decoded.end()) {
            it = decoded.emplace(instance.index, decode_mesh(ctx, instance.index)).first;
        }
        const tinygltf::Node& node = ctx.model.nodes[static_cast<std::size_t>(instance.node)];
        const tinygltf::Mesh& mesh = ctx.model.meshes[static_cast<std::size_t>(instance.index)];
        std::string name = !node.name.empty() ? node.name
                           : !mesh.name.empty()
                               ? mesh.name
                               : item_path("meshes", static_cast<std::size_t>(instance.index));
        for (std::size_t p = 0; p < it->second.size(); ++p) {
            const std::string suffix = it->second.size() > 1 ? " #" + std::to_string(p) : "";
            ctx.scene.meshes.push_back(instantiate(it->second[p], instance, name + suffix));
        }
    }
}

}  // namespace lpe::render::gltf
