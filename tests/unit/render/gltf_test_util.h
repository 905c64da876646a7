// Helpers for the glTF loader tests: a builder for small glTF documents with one binary buffer
// (written as a base64 data URI or a GLB chunk), a fixture with a temporary directory, and
// message matchers.
#pragma once

#include "lpe/diagnostic.h"
#include "render/gltf_loader.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace lpe::render::test {

using nlohmann::json;

inline std::string base64(const std::vector<std::uint8_t>& bytes) {
    static const char* kAlphabet =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        const std::uint32_t b0 = bytes[i];
        const std::uint32_t b1 = i + 1 < bytes.size() ? bytes[i + 1] : 0;
        const std::uint32_t b2 = i + 2 < bytes.size() ? bytes[i + 2] : 0;
        const std::uint32_t triple = (b0 << 16) | (b1 << 8) | b2;
        out += kAlphabet[(triple >> 18) & 63];
        out += kAlphabet[(triple >> 12) & 63];
        out += i + 1 < bytes.size() ? kAlphabet[(triple >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? kAlphabet[triple & 63] : '=';
    }
    return out;
}

inline std::vector<std::uint8_t> read_bytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_text(const std::filesystem::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

/// Builds a glTF document whose bufferViews all live in one buffer.
class GltfBuilder {
public:
    GltfBuilder() {
        doc = {{"asset", {{"version", "2.0"}}},
               {"scene", 0},
               {"scenes", json::array({json{{"nodes", json::array()}}})},
               {"nodes", json::array()}};
    }

    /// Appends bytes as a new bufferView, 4-byte aligned; returns its index.
    int add_view(const void* data, std::size_t size, std::size_t stride = 0) {
        while (m_bin.size() % 4 != 0) {
            m_bin.push_back(0);
        }
        json view = {{"buffer", 0}, {"byteOffset", m_bin.size()}, {"byteLength", size}};
        if (stride != 0) {
            view["byteStride"] = stride;
        }
        const auto* bytes = static_cast<const std::uint8_t*>(data);
        m_bin.insert(m_bin.end(), bytes, bytes + size);
        return append("bufferViews", view);
    }

    int add_accessor(int view,
                     int component_type,
                     std::size_t count,
                     const std::string& type,
                     std::size_t byte_offset = 0,
                     bool normalized = false) {
        json accessor = {{"bufferView", view},
                         {"componentType", component_type},
                         {"count", count},
                         {"type", type}};
        if (byte_offset != 0) {
            accessor["byteOffset"] = byte_offset;
        }
        if (normalized) {
            accessor["normalized"] = true;
        }
        return append("accessors", accessor);
    }

    int add_floats(const std::vector<float>& values, const std::string& type) {
        const std::size_t n = type == "VEC3" ? 3 : type == "VEC2" ? 2 : 1;
        const int view = add_view(values.data(), values.size() * sizeof(float));
        return add_accessor(view, 5126, values.size() / n, type);
    }

    template <typename T>
    int add_indices(const std::vector<T>& indices) {
        const int component = sizeof(T) == 1 ? 5121 : sizeof(T) == 2 ? 5123 : 5125;
        const int view = add_view(indices.data(), indices.size() * sizeof(T));
        return add_accessor(view, component, indices.size(), "SCALAR");
    }

    /// A mesh with one primitive over `positions` (and the given extra primitive fields).
    int add_mesh(const std::vector<float>& positions,
                 const std::vector<std::uint16_t>& indices,
                 json primitive = json::object()) {
        primitive["attributes"]["POSITION"] = add_floats(positions, "VEC3");
        if (!indices.empty()) {
            primitive["indices"] = add_indices(indices);
        }
        return append("meshes", json{{"primitives", json::array({primitive})}});
    }

    /// The unit right triangle in the xy plane, facing +z.
    int add_triangle(json primitive = json::object()) {
        primitive["attributes"]["NORMAL"] = add_floats({0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3");
        return add_mesh({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2}, primitive);
    }

    /// Appends a node; a root node is also listed in scene 0.
    int add_node(const json& node, bool root = true) {
        const int index = append("nodes", node);
        if (root) {
            doc["scenes"][0]["nodes"].push_back(index);
        }
        return index;
    }

    int add_camera(const std::string& name = "", double yfov = 0.8) {
        json camera = {{"type", "perspective"}, {"perspective", {{"yfov", yfov}, {"znear", 0.1}}}};
        if (!name.empty()) {
            camera["name"] = name;
        }
        return append("cameras", camera);
    }

    int add_material(const json& material) { return append("materials", material); }

    int append(const std::string& array, const json& item) {
        doc[array].push_back(item);
        return static_cast<int>(doc[array].size()) - 1;
    }

    /// The document with the buffer embedded as a base64 data URI.
    json gltf() const {
        json out = doc;
        if (!m_bin.empty()) {
            out["buffers"] = json::array(
                {json{{"byteLength", m_bin.size()},
                      {"uri", "data:application/octet-stream;base64," + base64(m_bin)}}});
        }
        return out;
    }

    /// The document as a GLB: a JSON chunk and the buffer as the BIN chunk.
    std::vector<std::uint8_t> glb() const {
        json out = doc;
        std::vector<std::uint8_t> bin = m_bin;
        while (bin.size() % 4 != 0) {
            bin.push_back(0);
        }
        out["buffers"] = json::array({json{{"byteLength", m_bin.size()}}});
        std::string text = out.dump();
        while (text.size() % 4 != 0) {
            text += ' ';
        }
        std::vector<std::uint8_t> file;
        const auto put32 = [&](std::uint32_t v) {
            for (int i = 0; i < 4; ++i) {
                file.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
            }
        };
        put32(0x46546C67);  // "glTF"
        put32(2);
        put32(static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
        put32(static_cast<std::uint32_t>(text.size()));
        put32(0x4E4F534A);  // "JSON"
        file.insert(file.end(), text.begin(), text.end());
        put32(static_cast<std::uint32_t>(bin.size()));
        put32(0x004E4942);  // "BIN\0"
        file.insert(file.end(), bin.begin(), bin.end());
        return file;
    }

    json doc;

private:
    std::vector<std::uint8_t> m_bin;
};

/// All messages, one a line, for failure output.
inline std::string messages(const std::vector<Diagnostic>& diagnostics) {
    std::string text;
    for (const Diagnostic& d : diagnostics) {
        text += d.message + "\n";
        for (const std::string& note : d.notes) {
            text += "  note: " + note + "\n";
        }
    }
    return text;
}

/// The diagnostics whose message contains `text`.
inline std::vector<Diagnostic> containing(const std::vector<Diagnostic>& diagnostics,
                                          const std::string& text) {
    std::vector<Diagnostic> found;
    for (const Diagnostic& d : diagnostics) {
        if (d.message.find(text) != std::string::npos) {
            found.push_back(d);
        }
    }
    return found;
}

inline constexpr float kEps = 1e-5f;

#define EXPECT_VEC3(v, ex, ey, ez)      \
    do {                                \
        EXPECT_NEAR((v).x, (ex), kEps); \
        EXPECT_NEAR((v).y, (ey), kEps); \
        EXPECT_NEAR((v).z, (ez), kEps); \
    } while (0)

#define EXPECT_RGB(c, er, eg, eb)       \
    do {                                \
        EXPECT_NEAR((c).r, (er), kEps); \
        EXPECT_NEAR((c).g, (eg), kEps); \
        EXPECT_NEAR((c).b, (eb), kEps); \
    } while (0)

inline float srgb_to_linear(float v) {
    return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

/// Each test gets its own directory for the files it writes, removed afterwards.
class GltfLoaderTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_dir = std::filesystem::path(::testing::TempDir())
                / ("lpe_gltf_" + std::string(info->name()) + "_" + std::to_string(getpid()));
        std::filesystem::remove_all(m_dir);
        std::filesystem::create_directories(m_dir);
    }
    void TearDown() override {
        std::error_code ec;
        std::filesystem::remove_all(m_dir, ec);
    }

    std::string path(const std::string& name = "scene.gltf") const {
        return (m_dir / name).string();
    }
    std::string write(const json& doc, const std::string& name = "scene.gltf") const {
        write_text(path(name), doc.dump(2));
        return path(name);
    }
    Expected<Scene> load(const json& doc, const LoadOptions& options = {}) const {
        return load_gltf(write(doc), options);
    }

    /// A triangle at node 0 (with `node`'s fields) and a camera at node 1.
    static GltfBuilder triangle_scene(json node = json::object()) {
        GltfBuilder b;
        node["mesh"] = b.add_triangle();
        b.add_node(node);
        b.add_node({{"camera", b.add_camera()}});
        return b;
    }

    void write_image(const std::string& name,
                     int width,
                     int height,
                     int channels,
                     const std::vector<float>& pixels,
                     OIIO::TypeDesc format) const {
        auto out = OIIO::ImageOutput::create(path(name));
        ASSERT_TRUE(out) << OIIO::geterror();
        OIIO::ImageSpec spec(width, height, channels, format);
        spec.attribute("oiio:UnassociatedAlpha", 1);  // write the values as given
        ASSERT_TRUE(out->open(path(name), spec)) << out->geterror();
        ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, pixels.data())) << out->geterror();
        out->close();
    }

    std::filesystem::path m_dir;
};

}  // namespace lpe::render::test
