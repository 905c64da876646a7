// Unit tests of load_gltf() on geometry and files: transforms, accessors, validation errors
// with their JSON paths, and missing, malformed or truncated files.
#include "render/gltf_loader.h"

#include "gltf_test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

namespace lpe::render {
namespace {

using test::containing;
using test::GltfBuilder;
using test::GltfLoaderTest;
using test::json;
using test::kEps;
using test::messages;
using test::srgb_to_linear;

// --- Geometry ------------------------------------------------------------------------------

TEST_F(GltfLoaderTest, TriangleIsFlattenedToWorldSpace) {
    const float s = std::sqrt(0.5f);  // a quarter turn about +z
    GltfBuilder b = triangle_scene(
        {{"translation", {1, 2, 3}}, {"rotation", {0, 0, s, s}}, {"scale", {2, 2, 2}}});
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    ASSERT_EQ(scene->meshes.size(), 1u);
    const Mesh& mesh = scene->meshes[0];
    ASSERT_EQ(mesh.positions.size(), 3u);
    EXPECT_VEC3(mesh.positions[0], 1, 2, 3);
    EXPECT_VEC3(mesh.positions[1], 1, 4, 3);
    EXPECT_VEC3(mesh.positions[2], -1, 2, 3);
    ASSERT_EQ(mesh.normals.size(), 3u);
    EXPECT_VEC3(mesh.normals[0], 0, 0, 1);
    EXPECT_EQ(mesh.indices, (std::vector<std::uint32_t>{0, 1, 2}));
    EXPECT_TRUE(mesh.uvs.empty());
    EXPECT_EQ(scene->source, path());
    EXPECT_TRUE(scene.warnings().empty()) << messages(scene.warnings());
}

TEST_F(GltfLoaderTest, ParentMatrixComposesWithChildTrs) {
    GltfBuilder b;
    const int mesh = b.add_triangle();
    const int child = b.add_node({{"mesh", mesh}, {"translation", {0, 1, 0}}}, false);
    b.add_node(
        {{"matrix", {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 10, 0, 0, 1}}, {"children", {child}}});
    b.add_node({{"camera", b.add_camera()}});
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    ASSERT_EQ(scene->meshes.size(), 1u);
    EXPECT_VEC3(scene->meshes[0].positions[0], 10, 2, 0);
    EXPECT_VEC3(scene->meshes[0].positions[1], 12, 2, 0);
}

TEST_F(GltfLoaderTest, MirroringTransformKeepsFrontFaces) {
    GltfBuilder b = triangle_scene({{"scale", {-1, 1, 1}}});
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    EXPECT_EQ(scene->meshes[0].indices, (std::vector<std::uint32_t>{0, 2, 1}));
    EXPECT_VEC3(scene->meshes[0].normals[0], 0, 0, 1);
}

TEST_F(GltfLoaderTest, PrimitiveWithoutIndicesIsATriangleList) {
    GltfBuilder b;
    b.add_node({{"mesh", b.add_mesh({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1}, {})}});
    b.add_node({{"camera", b.add_camera()}});
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    EXPECT_EQ(scene->meshes[0].indices, (std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5}));
    EXPECT_TRUE(scene->meshes[0].normals.empty());
}

TEST_F(GltfLoaderTest, InterleavedAttributesHonourStrideAndOffset) {
    GltfBuilder b;
    // position, normal, position, normal, ...: a 24-byte stride, normals 12 bytes in.
    const std::vector<float> interleaved = {0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0};
    const int view = b.add_view(interleaved.data(), interleaved.size() * sizeof(float), 24);
    json primitive;
    primitive["attributes"]["POSITION"] = b.add_accessor(view, 5126, 3, "VEC3");
    primitive["attributes"]["NORMAL"] = b.add_accessor(view, 5126, 3, "VEC3", 12);
    const int mesh = b.append("meshes", {{"primitives", {primitive}}});
    b.add_node({{"mesh", mesh}});
    b.add_node({{"camera", b.add_camera()}});
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    const Mesh& m = scene->meshes[0];
    EXPECT_VEC3(m.positions[1], 1, 0, 0);
    EXPECT_VEC3(m.positions[2], 0, 1, 0);
    EXPECT_VEC3(m.normals[2], 0, 1, 0);
}

TEST_F(GltfLoaderTest, ReadsEveryIndexComponentType) {
    GltfBuilder b;
    const std::vector<float> positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const json by_byte = {{"indices", b.add_indices(std::vector<std::uint8_t>{2, 1, 0})}};
    const json by_int = {{"indices", b.add_indices(std::vector<std::uint32_t>{1, 2, 0})}};
    b.add_node({{"mesh", b.add_mesh(positions, {}, by_byte)}});
    b.add_node({{"mesh", b.add_mesh(positions, {0, 2, 1})}});
    b.add_node({{"mesh", b.add_mesh(positions, {}, by_int)}});
    b.add_node({{"camera", b.add_camera()}});
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    ASSERT_EQ(scene->meshes.size(), 3u);
    EXPECT_EQ(scene->meshes[0].indices, (std::vector<std::uint32_t>{2, 1, 0}));
    EXPECT_EQ(scene->meshes[1].indices, (std::vector<std::uint32_t>{0, 2, 1}));
    EXPECT_EQ(scene->meshes[2].indices, (std::vector<std::uint32_t>{1, 2, 0}));
}

TEST_F(GltfLoaderTest, ReadsFloatAndNormalizedTexcoords) {
    GltfBuilder b;
    const std::vector<std::uint16_t> uv16 = {0, 65535, 65535, 0, 32768, 16384};
    const int view = b.add_view(uv16.data(), uv16.size() * 2);
    const json normalized = {
        {"attributes", {{"TEXCOORD_0", b.add_accessor(view, 5123, 3, "VEC2", 0, true)}}}};
    const json floats = {
        {"attributes", {{"TEXCOORD_0", b.add_floats({0.5f, 0.25f, 1, 1, 0, 0}, "VEC2")}}}};
    b.add_node({{"mesh", b.add_mesh({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2}, normalized)}});
    b.add_node({{"mesh", b.add_mesh({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2}, floats)}});
    b.add_node({{"camera", b.add_camera()}});
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    const auto& uv = scene->meshes[0].uvs;
    ASSERT_EQ(uv.size(), 6u);
    EXPECT_FLOAT_EQ(uv[0], 0.0f);
    EXPECT_FLOAT_EQ(uv[1], 1.0f);
    EXPECT_NEAR(uv[4], 32768.0f / 65535.0f, 1e-6f);
    EXPECT_EQ(scene->meshes[1].uvs, (std::vector<float>{0.5f, 0.25f, 1, 1, 0, 0}));
}

TEST_F(GltfLoaderTest, SparseAccessorReplacesListedElements) {
    GltfBuilder b;
    json primitive;
    primitive["attributes"]["POSITION"] = b.add_floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
    b.add_mesh({0, 0, 0, 9, 9, 9, 0, 1, 0}, {0, 1, 2});
    const std::vector<std::uint8_t> which = {1};
    const std::vector<float> value = {5, 6, 7};
    const int indices = b.add_view(which.data(), 1);
    const int values = b.add_view(value.data(), 12);
    b.doc["accessors"][0]["sparse"] = {
        {"count", 1},
        {"indices", {{"bufferView", indices}, {"componentType", 5121}}},
        {"values", {{"bufferView", values}}}};
    b.doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 0;
    b.add_node({{"mesh", 0}});
    b.add_node({{"camera", b.add_camera()}});
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    EXPECT_VEC3(scene->meshes[0].positions[1], 5, 6, 7);
    EXPECT_VEC3(scene->meshes[0].positions[2], 0, 1, 0);
}

TEST_F(GltfLoaderTest, MeshUsedByTwoNodesIsInstancedTwice) {
    GltfBuilder b;
    const int mesh = b.add_triangle();
    b.add_node({{"mesh", mesh}});
    b.add_node({{"mesh", mesh}, {"translation", {0, 0, 5}}});
    b.add_node({{"camera", b.add_camera()}});
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    ASSERT_EQ(scene->meshes.size(), 2u);
    EXPECT_VEC3(scene->meshes[1].positions[0], 0, 0, 5);
}

TEST_F(GltfLoaderTest, NonTriangleModesWarnOnceAndAreSkipped) {
    GltfBuilder b = triangle_scene();
    b.add_node({{"mesh", b.add_mesh({0, 0, 0, 1, 0, 0}, {0, 1}, {{"mode", 1}})}});
    b.add_node({{"mesh", b.add_mesh({0, 0, 0, 1, 0, 0}, {0, 1}, {{"mode", 1}})}});
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    EXPECT_EQ(scene->meshes.size(), 1u);
    const auto found = containing(scene.warnings(), "mode LINES (1) are not supported");
    ASSERT_EQ(found.size(), 1u) << messages(scene.warnings());
    EXPECT_EQ(found[0].message.rfind(path() + ": meshes[1].primitives[0].mode: ", 0), 0u);
}

// --- Validation ----------------------------------------------------------------------------

TEST_F(GltfLoaderTest, IndexOutOfRangeNamesTheJsonPath) {
    GltfBuilder b;
    b.add_node({{"mesh", b.add_mesh({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 57})}});
    b.add_node({{"camera", b.add_camera()}});
    const auto scene = load(b.gltf());
    ASSERT_FALSE(scene);
    ASSERT_EQ(scene.errors().size(), 1u) << messages(scene.errors());
    EXPECT_EQ(scene.errors()[0].message,
              path() + ": meshes[0].primitives[0].indices: index 57 is out of range (3 vertices)");
    EXPECT_EQ(scene.errors()[0].severity, Severity::Error);
}

TEST_F(GltfLoaderTest, AccessorPastItsBufferViewIsAnError) {
    GltfBuilder b = triangle_scene();
    b.doc["accessors"][1]["count"] = 4;  // POSITION: 4 elements in a 36-byte view
    const auto scene = load(b.gltf());
    ASSERT_FALSE(scene);
    const auto found = containing(scene.errors(),
                                  ": meshes[0].primitives[0].attributes.POSITION: accessor 1 (4 "
                                  "elements of 12 bytes from byteOffset 0) does not fit in "
                                  "bufferViews[1] (byteLength 36)");
    EXPECT_EQ(found.size(), 1u) << messages(scene.errors());
}

TEST_F(GltfLoaderTest, BufferViewPastItsBufferIsAnError) {
    GltfBuilder b = triangle_scene();
    b.doc["bufferViews"][2]["byteLength"] = 600;  // the index view
    const auto scene = load(b.gltf());
    ASSERT_FALSE(scene);
    const auto found =
        containing(scene.errors(), "meshes[0].primitives[0].indices: bufferViews[2]");
    ASSERT_EQ(found.size(), 1u) << messages(scene.errors());
    EXPECT_NE(found[0].message.find("runs past the end of buffers[0]"), std::string::npos);
}

TEST_F(GltfLoaderTest, BufferShorterThanItsByteLengthIsAnError) {
    GltfBuilder b = triangle_scene();
    json doc = b.gltf();
    doc["buffers"][0]["byteLength"] = doc["buffers"][0]["byteLength"].get<int>() + 100;
    const auto scene = load(doc);
    ASSERT_FALSE(scene);
    EXPECT_EQ(scene.errors()[0].message.rfind(path() + ": not a valid glTF file: ", 0), 0u)
        << messages(scene.errors());
}

TEST_F(GltfLoaderTest, WrongAccessorTypeIsAnError) {
    GltfBuilder b = triangle_scene();
    b.doc["accessors"][0]["type"] = "VEC2";  // NORMAL
    b.doc["accessors"][0]["count"] = 3;
    const auto scene = load(b.gltf());
    ASSERT_FALSE(scene);
    EXPECT_EQ(containing(scene.errors(),
                         "meshes[0].primitives[0].attributes.NORMAL: accessor 0 "
                         "holds float VEC2; expected float VEC3")
                  .size(),
              1u)
        << messages(scene.errors());
}

TEST_F(GltfLoaderTest, BrokenReferencesAreErrors) {
    GltfBuilder b = triangle_scene();
    b.doc["nodes"][0]["mesh"] = 5;
    b.doc["nodes"][1]["children"] = {7};
    const auto scene = load(b.gltf());
    ASSERT_FALSE(scene);
    EXPECT_EQ(
        containing(scene.errors(), "nodes[0].mesh: mesh 5 does not exist (the file has 1)").size(),
        1u)
        << messages(scene.errors());
    EXPECT_EQ(containing(scene.errors(), "nodes[1].children[0]: node 7 does not exist").size(), 1u);
}

TEST_F(GltfLoaderTest, NodeCycleIsAnErrorNotAHang) {
    GltfBuilder b = triangle_scene();
    b.doc["nodes"][0]["children"] = {1};
    b.doc["nodes"][1]["children"] = {0};
    const auto scene = load(b.gltf());
    ASSERT_FALSE(scene);
    EXPECT_FALSE(containing(scene.errors(), "is reached twice").empty())
        << messages(scene.errors());
}

// --- Files ---------------------------------------------------------------------------------

TEST_F(GltfLoaderTest, MissingFileIsAnError) {
    const auto scene = load_gltf(path("nowhere.gltf"));
    ASSERT_FALSE(scene);
    EXPECT_EQ(scene.errors()[0].message,
              path("nowhere.gltf") + ": cannot open the file: it does not exist");
}

TEST_F(GltfLoaderTest, OtherFileTypesAreRejected) {
    test::write_text(path("scene.obj"), "v 0 0 0\n");
    const auto scene = load_gltf(path("scene.obj"));
    ASSERT_FALSE(scene);
    EXPECT_EQ(scene.errors()[0].message,
              path("scene.obj") + ": not a glTF file (expected .gltf or .glb)");
}

TEST_F(GltfLoaderTest, MalformedJsonIsAnError) {
    test::write_text(path(), "{ \"asset\": {\"version\": \"2.0\"}, \"nodes\": [ ");
    const auto scene = load_gltf(path());
    ASSERT_FALSE(scene);
    EXPECT_EQ(scene.errors()[0].message.rfind(path() + ": not a valid glTF file: ", 0), 0u)
        << messages(scene.errors());
}

TEST_F(GltfLoaderTest, DamagedBytesInMessagesAreEscaped) {
    test::write_text(path(), std::string("{ \"asset\": \x01\xff\xfe }"));
    const auto scene = load_gltf(path());
    ASSERT_FALSE(scene);
    for (const char c : scene.errors()[0].message) {
        EXPECT_TRUE(static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7f)
            << scene.errors()[0].message;
    }
}

TEST_F(GltfLoaderTest, GlbLoadsAndTruncatedGlbIsAnError) {
    const std::vector<std::uint8_t> glb = triangle_scene().glb();
    std::ofstream(path("scene.glb"), std::ios::binary)
        .write(reinterpret_cast<const char*>(glb.data()), static_cast<std::streamsize>(glb.size()));
    auto scene = load_gltf(path("scene.glb"));
    ASSERT_TRUE(scene) << messages(scene.errors());
    EXPECT_VEC3(scene->meshes[0].positions[1], 1, 0, 0);

    std::ofstream(path("cut.glb"), std::ios::binary)
        .write(reinterpret_cast<const char*>(glb.data()),
               static_cast<std::streamsize>(glb.size() - 10));
    scene = load_gltf(path("cut.glb"));
    ASSERT_FALSE(scene);
    EXPECT_EQ(scene.errors()[0].message.rfind(path("cut.glb") + ": not a valid glTF binary: ", 0),
              0u)
        << messages(scene.errors());
}

TEST_F(GltfLoaderTest, GlbImageViewPastItsBufferIsAnError) {
    GltfBuilder b = triangle_scene();
    b.doc["images"] = {{{"bufferView", 0}, {"mimeType", "image/png"}}};
    b.doc["bufferViews"][0]["byteLength"] = 4096;
    const std::vector<std::uint8_t> glb = b.glb();
    std::ofstream(path("image.glb"), std::ios::binary)
        .write(reinterpret_cast<const char*>(glb.data()), static_cast<std::streamsize>(glb.size()));
    const auto scene = load_gltf(path("image.glb"));
    ASSERT_FALSE(scene);
    EXPECT_FALSE(containing(scene.errors(), "runs past the end of its buffer").empty())
        << messages(scene.errors());
}

}  // namespace
}  // namespace lpe::render
