// Reading glTF accessors into arrays, every byte range checked against its bufferView and
// buffer first (strides, offsets and sparse substitution included).
#pragma once

#include "gltf_context.h"

#include <cstdint>
#include <string>
#include <vector>

namespace lpe::render::gltf {

/// What an attribute or index accessor must look like.
struct AccessorFormat {
    int type = TINYGLTF_TYPE_SCALAR;   ///< TINYGLTF_TYPE_*
    std::vector<int> component_types;  ///< the TINYGLTF_COMPONENT_TYPE_* accepted
    /// Integer components must be `normalized` and are mapped to [0, 1] (texture coordinates);
    /// otherwise integers are read as they are (indices).
    bool normalized_integers = false;
    /// Vertex attributes honour bufferView.byteStride; indices are always tightly packed.
    bool vertex_attribute = true;
};

/// Reads accessor `accessor` as `format` into `out` (count * components values) and `count`.
/// Any mismatch or out-of-bounds byte range is an error at `where` (the referring JSON path,
/// such as "meshes[0].primitives[1].attributes.POSITION"); returns false then.
bool read_float_accessor(LoadContext& ctx,
                         int accessor,
                         const std::string& where,
                         const AccessorFormat& format,
                         std::vector<float>& out,
                         std::size_t& count);

/// As read_float_accessor for unsigned integer scalars (triangle indices).
bool read_index_accessor(LoadContext& ctx,
                         int accessor,
                         const std::string& where,
                         std::vector<std::uint32_t>& out);

}  // namespace lpe::render::gltf
