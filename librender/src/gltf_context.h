// The glTF loader's shared state and helpers, and the steps load_gltf() runs in order.
//
// Every message starts with the file and a JSON path ("scene.gltf: meshes[2].indices: ...").
// tinygltf hands extensions and extras over as generic tinygltf::Value trees; the readers here
// check each value's type before use (Value::Get asserts on a wrong type).
#pragma once

#include "lpe/diagnostic.h"
#include "render/gltf_loader.h"
#include "render/scene.h"

#include <tiny_gltf.h>

#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace lpe::render::gltf {

/// "meshes[2]", "primitives[0]": one element of a JSON array.
std::string item_path(std::string_view array, std::size_t index);

/// Errors and warnings of one load. Warnings given a key are reported once, however often
/// the file repeats them, with a count of the other places.
class DiagnosticSink {
public:
    explicit DiagnosticSink(std::string file) : m_file(std::move(file)) {}

    void error(const std::string& where,
               const std::string& what,
               std::vector<std::string> notes = {},
               ErrorKind kind = ErrorKind::SyntaxError);
    void warn(const std::string& where, const std::string& what);
    void warn_once(const std::string& key, const std::string& where, const std::string& what);

    bool has_errors() const { return !m_errors.empty(); }
    std::vector<Diagnostic> take_errors() { return std::move(m_errors); }
    /// The warnings, each repeated one saying in how many more places it occurred.
    std::vector<Diagnostic> take_warnings();

private:
    std::string message(const std::string& where, const std::string& what) const;

    std::string m_file;
    std::vector<Diagnostic> m_errors;
    std::vector<Diagnostic> m_warnings;
    std::map<std::string, std::pair<std::size_t, std::size_t>> m_once;  ///< key: index, repeats
};

/// Everything the steps share while one file loads.
struct LoadContext {
    LoadContext(const std::string& file_path, const tinygltf::Model& gltf_model);

    std::string file;      ///< as given by the caller, the prefix of every message
    std::string base_dir;  ///< the file's directory, for relative URIs ("" = current)
    const tinygltf::Model& model;
    Scene scene;
    DiagnosticSink diagnostics;
    std::map<int, int> texture_of_image;  ///< glTF image -> Scene::textures, loaded once
    int default_material = -1;            ///< Scene::materials index, added when first needed

    void error(const std::string& where,
               const std::string& what,
               std::vector<std::string> notes = {},
               ErrorKind kind = ErrorKind::SyntaxError) {
        diagnostics.error(where, what, std::move(notes), kind);
    }
    void warn(const std::string& where, const std::string& what) { diagnostics.warn(where, what); }
    void warn_once(const std::string& key, const std::string& where, const std::string& what) {
        diagnostics.warn_once(key, where, what);
    }
};

// --- Reading tinygltf::Value trees -------------------------------------------------------

/// The member `key` of `object`, or null when `object` is not an object or lacks the key.
const tinygltf::Value* find_member(const tinygltf::Value& object, const std::string& key);

/// Reads the optional number `object.key` into `out`, unchanged when absent. A present
/// non-number is an error; a number outside [lo, hi] is clamped with a warning. Returns false
/// after an error.
bool read_number(LoadContext& ctx,
                 const tinygltf::Value& object,
                 const std::string& key,
                 const std::string& where,
                 float& out,
                 float lo = -3.4e38f,
                 float hi = 3.4e38f);

/// A number tinygltf already parsed, clamped to [lo, hi] with a warning at `where`.
float clamp_number(LoadContext& ctx, double value, const std::string& where, float lo, float hi);

/// As read_number for an array of three numbers, each clamped to [lo, hi].
bool read_rgb(LoadContext& ctx,
              const tinygltf::Value& object,
              const std::string& key,
              const std::string& where,
              Rgb& out,
              float lo = 0.0f,
              float hi = 3.4e38f);

/// Reads `extras.lpe_label` (a string, or a number written in decimal: 1 -> "1") into
/// `label`. Returns true if the key is present; another type is an error.
bool read_label(LoadContext& ctx,
                const tinygltf::Value& extras,
                const std::string& where,
                std::string& label);

/// Checks the keys starting with "lpe_" of an extras object: one that belongs elsewhere is an
/// error saying where, any other unknown one an error naming the closest accepted key. Other
/// keys belong to the user and are left alone.
void check_lpe_keys(LoadContext& ctx,
                    const tinygltf::Value& extras,
                    const std::string& where,
                    const std::vector<std::string>& accepted);

/// The candidate closest to `name` by edit distance if it is close enough to be a typo.
std::string closest_name(const std::string& name, const std::vector<std::string>& candidates);

/// A "did you mean" note for `name` among `candidates`, or none.
std::vector<std::string> did_you_mean(const std::string& name,
                                      const std::vector<std::string>& candidates);

// --- The steps, in the order load_gltf() runs them ------------------------------------------

/// Extensions: an unsupported one in extensionsRequired is an error, any other unsupported
/// one the file uses is one warning. Also warns about animations and skins.
void check_extensions_and_features(LoadContext& ctx);

/// Converts every glTF material, in order, so that glTF material i is Scene material i.
void convert_materials(LoadContext& ctx);

/// The Scene::materials index of the glTF default material, appended on first use.
int default_material(LoadContext& ctx);

/// The Scene::textures index of glTF texture `texture`, loading its image on first use, or -1
/// when it cannot be used (with a warning or an error). `where` is the referring textureInfo.
int scene_texture(LoadContext& ctx, int texture, const std::string& where);

/// A node of the scene reached by the traversal, with what it refers to.
struct NodeInstance {
    int node = -1;
    int index = -1;  ///< the mesh, light or camera of the node
    Transform world_from_local;
    std::string label;  ///< the node's lpe_label or its nearest ancestor's
};

/// The scene's nodes flattened, in depth-first order, children in file order.
struct SceneGraph {
    int scene = -1;  ///< the glTF scene used; -1 = every root node (the file has no scenes)
    std::vector<NodeInstance> meshes;
    std::vector<NodeInstance> lights;
    std::vector<NodeInstance> cameras;
};

/// Walks model.defaultScene (or scene 0, or every root node), composing transforms and
/// inheriting labels. Broken references and non-tree hierarchies are errors.
SceneGraph traverse_scene(LoadContext& ctx);

/// Appends one world-space Scene mesh per triangle primitive of every mesh instance.
void flatten_meshes(LoadContext& ctx, const std::vector<NodeInstance>& instances);

/// Appends a PunctualLight per KHR_lights_punctual instance.
void place_lights(LoadContext& ctx, const std::vector<NodeInstance>& instances);

/// Sets Scene::camera from the camera `options.camera` names (a node's or a camera's name), or
/// the first one; `scene` is SceneGraph::scene, for messages.
void choose_camera(LoadContext& ctx,
                   const std::vector<NodeInstance>& instances,
                   const LoadOptions& options,
                   int scene);

/// Reads lpe_environment from the scene's extras, else the file's or the asset's.
void read_environment(LoadContext& ctx, int scene);

/// lpe_ keys where the loader never reads them (a mesh's or a camera's extras, say) are errors:
/// a label put on Blender's mesh data instead of its object would otherwise vanish silently.
void check_misplaced_lpe_keys(LoadContext& ctx);

/// Warns about label strings an expression cannot tell apart: object (or light) label 'mX'
/// and material label 'X', object label 'mcoat' or 'msheen' and the lobe labels.
void check_label_collisions(LoadContext& ctx);

}  // namespace lpe::render::gltf
