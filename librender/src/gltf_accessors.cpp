// Accessor reading: bounds checks against bufferViews and buffers, component decoding and
// sparse substitution.
#include "gltf_accessors.h"

#include <algorithm>
#include <cstring>
#include <limits>

namespace lpe::render::gltf {

namespace {

std::string type_name(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return "SCALAR";
        case TINYGLTF_TYPE_VEC2:
            return "VEC2";
        case TINYGLTF_TYPE_VEC3:
            return "VEC3";
        case TINYGLTF_TYPE_VEC4:
            return "VEC4";
        case TINYGLTF_TYPE_MAT2:
            return "MAT2";
        case TINYGLTF_TYPE_MAT3:
            return "MAT3";
        case TINYGLTF_TYPE_MAT4:
            return "MAT4";
        default:
            return "type " + std::to_string(type);
    }
}

std::string component_name(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
            return "byte";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return "unsigned byte";
        case TINYGLTF_COMPONENT_TYPE_SHORT:
            return "short";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return "unsigned short";
        case TINYGLTF_COMPONENT_TYPE_INT:
            return "int";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
            return "unsigned int";
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return "float";
        case TINYGLTF_COMPONENT_TYPE_DOUBLE:
            return "double";
        default:
            return "component type " + std::to_string(component_type);
    }
}

std::string expected_text(const AccessorFormat& format) {
    std::string text;
    for (std::size_t i = 0; i < format.component_types.size(); ++i) {
        const bool last = i + 1 == format.component_types.size();
        text += i == 0 ? "" : (last ? " or " : ", ");
        const int c = format.component_types[i];
        text +=
            (format.normalized_integers && c != TINYGLTF_COMPONENT_TYPE_FLOAT ? "normalized " : "")
            + component_name(c);
    }
    return text + " " + type_name(format.type);
}

/// One component as a number; integers normalized to [0, 1] (or [-1, 1]) when asked.
double component(const unsigned char* p, int component_type, bool normalize) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return normalize ? p[0] / 255.0 : p[0];
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            const auto v = static_cast<std::int8_t>(p[0]);
            return normalize ? std::max(v / 127.0, -1.0) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            std::uint16_t v = 0;
            std::memcpy(&v, p, 2);
            return normalize ? v / 65535.0 : v;
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            std::int16_t v = 0;
            std::memcpy(&v, p, 2);
            return normalize ? std::max(v / 32767.0, -1.0) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            std::uint32_t v = 0;
            std::memcpy(&v, p, 4);
            return v;
        }
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float v = 0;
            std::memcpy(&v, p, 4);
            return v;
        }
        default:
            return 0;
    }
}

/// Where `count` elements of `element_size` bytes start, and their stride, after checking that
/// they lie inside bufferView `view` and the view inside its buffer.
struct ByteRange {
    const unsigned char* first = nullptr;
    std::size_t stride = 0;
};

bool locate(LoadContext& ctx,
            int view,
            std::size_t byte_offset,
            std::size_t count,
            std::size_t element_size,
            bool strided,
            const std::string& where,
            const std::string& subject,
            ByteRange& out) {
    const tinygltf::Model& model = ctx.model;
    if (view < 0 || static_cast<std::size_t>(view) >= model.bufferViews.size()) {
        ctx.error(where, subject + " refers to bufferView " + std::to_string(view)
                             + ", which does not exist (the file has "
                             + std::to_string(model.bufferViews.size()) + ")");
        return false;
    }
    const std::string view_path = item_path("bufferViews", static_cast<std::size_t>(view));
    const tinygltf::BufferView& bv = model.bufferViews[static_cast<std::size_t>(view)];
    if (bv.buffer < 0 || static_cast<std::size_t>(bv.buffer) >= model.buffers.size()) {
        ctx.error(where, view_path + " refers to buffer " + std::to_string(bv.buffer)
                             + ", which does not exist");
        return false;
    }
    const std::size_t buffer_size = model.buffers[static_cast<std::size_t>(bv.buffer)].data.size();
    if (bv.byteOffset > buffer_size || bv.byteLength > buffer_size - bv.byteOffset) {
        ctx.error(where, view_path + " (bytes " + std::to_string(bv.byteOffset) + " to "
                             + std::to_string(bv.byteOffset + bv.byteLength)
                             + ") runs past the end of "
                             + item_path("buffers", static_cast<std::size_t>(bv.buffer)) + " ("
                             + std::to_string(buffer_size) + " bytes)");
        return false;
    }
    const std::size_t stride = strided && bv.byteStride != 0 ? bv.byteStride : element_size;
    if (stride < element_size) {
        ctx.error(where, view_path + ".byteStride " + std::to_string(stride)
                             + " is smaller than one element of " + subject + " ("
                             + std::to_string(element_size) + " bytes)");
        return false;
    }
    // Compare without overflowing: offset + stride * (count - 1) + element_size <= byteLength.
    const std::size_t length = bv.byteLength;
    const bool fits = count == 0
                      || (byte_offset <= length && element_size <= length - byte_offset
                          && (count - 1) <= (length - byte_offset - element_size) / stride);
    if (!fits) {
        ctx.error(where, subject + " (" + std::to_string(count) + " elements of "
                             + std::to_string(element_size) + " bytes from byteOffset "
                             + std::to_string(byte_offset) + ") does not fit in " + view_path
                             + " (byteLength " + std::to_string(length) + ")");
        return false;
    }
    out.first = model.buffers[static_cast<std::size_t>(bv.buffer)].data.data() + bv.byteOffset
                + byte_offset;
    out.stride = stride;
    return true;
}

template <typename T>
void decode_elements(const ByteRange& range,
                     std::size_t count,
                     int component_type,
                     int components,
                     bool normalize,
                     T* out) {
    const std::size_t size = static_cast<std::size_t>(
        tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(component_type)));
    for (std::size_t i = 0; i < count; ++i) {
        const unsigned char* element = range.first + i * range.stride;
        for (int c = 0; c < components; ++c) {
            *out++ = static_cast<T>(
                component(element + static_cast<std::size_t>(c) * size, component_type, normalize));
        }
    }
}

bool is_index_type(int component_type) {
    return component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE
           || component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT
           || component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
}

/// Replaces the elements a sparse accessor lists with its values.
template <typename T>
bool apply_sparse(LoadContext& ctx,
                  const tinygltf::Accessor& accessor,
                  const std::string& where,
                  bool normalize,
                  std::vector<T>& out) {
    const auto& sparse = accessor.sparse;
    const int components =
        tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(accessor.type));
    const std::size_t element_size = static_cast<std::size_t>(components)
                                     * static_cast<std::size_t>(tinygltf::GetComponentSizeInBytes(
                                         static_cast<std::uint32_t>(accessor.componentType)));
    if (sparse.count < 0 || static_cast<std::size_t>(sparse.count) > accessor.count
        || !is_index_type(sparse.indices.componentType) || sparse.indices.byteOffset < 0
        || sparse.values.byteOffset < 0) {
        ctx.error(where, "the sparse part of the accessor is malformed");
        return false;
    }
    const auto count = static_cast<std::size_t>(sparse.count);
    const std::size_t index_size = static_cast<std::size_t>(tinygltf::GetComponentSizeInBytes(
        static_cast<std::uint32_t>(sparse.indices.componentType)));
    ByteRange indices, values;
    if (!locate(ctx, sparse.indices.bufferView, static_cast<std::size_t>(sparse.indices.byteOffset),
                count, index_size, false, where, "the sparse indices", indices)
        || !locate(ctx, sparse.values.bufferView,
                   static_cast<std::size_t>(sparse.values.byteOffset), count, element_size, false,
                   where, "the sparse values", values)) {
        return false;
    }
    for (std::size_t k = 0; k < count; ++k) {
        const double target =
            component(indices.first + k * index_size, sparse.indices.componentType, false);
        if (target >= static_cast<double>(accessor.count)) {
            ctx.error(where, "sparse index " + std::to_string(static_cast<std::uint64_t>(target))
                                 + " is out of range (" + std::to_string(accessor.count)
                                 + " elements)");
            return false;
        }
        ByteRange one{values.first + k * element_size, element_size};
        decode_elements(
            one, 1, accessor.componentType, components, normalize,
            out.data() + static_cast<std::size_t>(target) * static_cast<std::size_t>(components));
    }
    return true;
}

template <typename T>
bool read_accessor(LoadContext& ctx,
                   int index,
                   const std::string& where,
                   const AccessorFormat& format,
                   std::vector<T>& out,
                   std::size_t& count) {
    const tinygltf::Model& model = ctx.model;
    if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size()) {
        ctx.error(where, "accessor " + std::to_string(index) + " does not exist (the file has "
                             + std::to_string(model.accessors.size()) + ")");
        return false;
    }
    const tinygltf::Accessor& accessor = model.accessors[static_cast<std::size_t>(index)];
    const int c = accessor.componentType;
    const bool accepted = std::find(format.component_types.begin(), format.component_types.end(), c)
                          != format.component_types.end();
    const bool integer = c != TINYGLTF_COMPONENT_TYPE_FLOAT;
    if (accessor.type != format.type || !accepted
        || (integer && accessor.normalized != format.normalized_integers)) {
        ctx.error(where, "accessor " + std::to_string(index) + " holds "
                             + (integer && accessor.normalized ? "normalized " : "")
                             + component_name(c) + " " + type_name(accessor.type) + "; expected "
                             + expected_text(format));
        return false;
    }
    const int components =
        tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(format.type));
    const std::size_t element_size = static_cast<std::size_t>(components)
                                     * static_cast<std::size_t>(tinygltf::GetComponentSizeInBytes(
                                         static_cast<std::uint32_t>(c)));
    const bool normalize = integer && format.normalized_integers;

    // Without a bufferView the elements start as zeros (glTF 2.0, 3.6.2.3). Bound the count
    // first: it is the file's claim, and nothing else limits the allocation then.
    constexpr std::size_t kMaxZeroElements = std::size_t{1} << 28;
    ByteRange range;
    if (accessor.bufferView >= 0) {
        if (!locate(ctx, accessor.bufferView, accessor.byteOffset, accessor.count, element_size,
                    format.vertex_attribute, where, "accessor " + std::to_string(index), range)) {
            return false;
        }
    } else if (accessor.count > kMaxZeroElements) {
        ctx.error(where, "accessor " + std::to_string(index) + " has no bufferView and "
                             + std::to_string(accessor.count) + " elements");
        return false;
    }
    count = accessor.count;
    out.assign(count * static_cast<std::size_t>(components), T{});
    if (accessor.bufferView >= 0) {
        decode_elements(range, count, c, components, normalize, out.data());
    }
    return !accessor.sparse.isSparse || apply_sparse(ctx, accessor, where, normalize, out);
}

}  // namespace

bool read_float_accessor(LoadContext& ctx,
                         int accessor,
                         const std::string& where,
                         const AccessorFormat& format,
                         std::vector<float>& out,
                         std::size_t& count) {
    return read_accessor(ctx, accessor, where, format, out, count);
}

bool read_index_accessor(LoadContext& ctx,
                         int accessor,
                         const std::string& where,
                         std::vector<std::uint32_t>& out) {
    const AccessorFormat format{
        TINYGLTF_TYPE_SCALAR,
        {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
         TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
        false,
        false};
    std::size_t count = 0;
    return read_accessor(ctx, accessor, where, format, out, count);
}

}  // namespace lpe::render::gltf
