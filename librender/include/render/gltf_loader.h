// Loading glTF 2.0 scenes (.gltf and .glb) into the renderer's Scene.
#pragma once

#include "lpe/diagnostic.h"
#include "render/scene.h"

#include <string>

namespace lpe::render {

struct LoadOptions {
    std::string camera;  ///< the camera node or camera name to use; empty = the first camera
};

/// Loads `path` with every mesh flattened to world space. Errors (missing file, malformed JSON,
/// bad buffers or indices, an unsupported extension in extensionsRequired, a reserved material
/// label) name the file and the JSON path, e.g. "meshes[2].primitives[0].indices". Warnings
/// (unsupported features that are ignored, label collisions such as an object labelled
/// "mirror" and a material labelled "irror") come back in warnings(), each named once.
Expected<Scene> load_gltf(const std::string& path, const LoadOptions& options = {});

}  // namespace lpe::render
