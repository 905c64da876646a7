// Unit tests of load_gltf(): geometry and transforms, validation errors with their JSON paths,
// labels, materials, lights, cameras, the environment, extensions and broken files.
#include "render/gltf_loader.h"

#include "gltf_test_util.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace lpe::render {
namespace {

namespace fs = std::filesystem;
using test::containing;
using test::GltfBuilder;
using test::json;
using test::messages;

constexpr float kEps = 1e-5f;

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

float srgb_to_linear(float v) {
    return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

class GltfLoaderTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_dir = fs::path(::testing::TempDir())
                / ("lpe_gltf_" + std::string(info->name()) + "_" + std::to_string(getpid()));
        fs::remove_all(m_dir);
        fs::create_directories(m_dir);
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(m_dir, ec);
    }

    std::string path(const std::string& name = "scene.gltf") const {
        return (m_dir / name).string();
    }
    std::string write(const json& doc, const std::string& name = "scene.gltf") const {
        test::write_text(path(name), doc.dump(2));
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

    fs::path m_dir;
};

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

// --- Labels --------------------------------------------------------------------------------

TEST_F(GltfLoaderTest, ObjectLabelsAreInheritedUntilReplaced) {
    GltfBuilder b;
    const int mesh = b.add_triangle();
    const int cleared = b.add_node({{"mesh", mesh}, {"extras", {{"lpe_label", ""}}}}, false);
    const int hero = b.add_node(
        {{"mesh", mesh}, {"extras", {{"lpe_label", "hero"}}}, {"children", {cleared}}}, false);
    const int plain = b.add_node({{"mesh", mesh}}, false);
    b.add_node(
        {{"extras", {{"lpe_label", "set"}, {"note", "user data"}}}, {"children", {plain, hero}}});
    b.add_node({{"camera", b.add_camera()}});
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    ASSERT_EQ(scene->meshes.size(), 3u);
    EXPECT_EQ(scene->meshes[0].object_label, "set");
    EXPECT_EQ(scene->meshes[1].object_label, "hero");
    EXPECT_EQ(scene->meshes[2].object_label, "");
}

TEST_F(GltfLoaderTest, NumericLabelsBecomeTheirDecimalText) {
    GltfBuilder b = triangle_scene({{"extras", {{"lpe_label", 1}}}});
    b.add_material({{"extras", {{"lpe_label", 2.5}}}});
    b.doc["meshes"][0]["primitives"][0]["material"] = 0;
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    EXPECT_EQ(scene->meshes[0].object_label, "1");
    EXPECT_EQ(scene->materials[0].label, "2.5");
}

TEST_F(GltfLoaderTest, MaterialLabelAndLightFlag) {
    GltfBuilder b = triangle_scene();
    b.add_material(
        {{"emissiveFactor", {1, 1, 1}}, {"extras", {{"lpe_label", "lamp"}, {"lpe_light", true}}}});
    b.add_material({{"extras", {{"lpe_light", 1}}}, {"emissiveFactor", {1, 0, 0}}});
    b.add_material({{"name", "plain"}});
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    EXPECT_EQ(scene->materials[0].label, "lamp");
    EXPECT_TRUE(scene->materials[0].is_light);
    EXPECT_TRUE(scene->materials[1].is_light);
    EXPECT_FALSE(scene->materials[2].is_light);
    EXPECT_EQ(scene->materials[2].name, "plain");
}

TEST_F(GltfLoaderTest, ReservedMaterialLabelsAreErrors) {
    for (const char* reserved : {"coat", "sheen"}) {
        GltfBuilder b = triangle_scene();
        b.add_material({{"extras", {{"lpe_label", reserved}}}});
        const auto scene = load(b.gltf());
        ASSERT_FALSE(scene) << reserved;
        const auto found = containing(scene.errors(), path() + ": materials[0].extras.lpe_label: "
                                                      "the material label '" + reserved
                                                          + "' is reserved");
        EXPECT_EQ(found.size(), 1u) << messages(scene.errors());
    }
}

TEST_F(GltfLoaderTest, LabelCollisionWarnsOncePerPair) {
    GltfBuilder b = triangle_scene({{"extras", {{"lpe_label", "mirror"}}}});
    b.add_node({{"mesh", 0}, {"extras", {{"lpe_label", "mirror"}}}});
    b.add_material({{"extras", {{"lpe_label", "irror"}}}});
    b.doc["meshes"][0]["primitives"][0]["material"] = 0;
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    const auto found = containing(scene.warnings(), "are both matched by");
    ASSERT_EQ(found.size(), 1u) << messages(scene.warnings());
    EXPECT_EQ(found[0].message, path() + ": object label 'mirror' and material label 'irror' are "
                                         "both matched by 'mirror'");
    EXPECT_EQ(found[0].severity, Severity::Warning);
}

TEST_F(GltfLoaderTest, ObjectLabelMatchingALobeLabelWarns) {
    GltfBuilder b = triangle_scene({{"extras", {{"lpe_label", "mcoat"}}}});
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    EXPECT_EQ(containing(scene.warnings(), "object label 'mcoat' and the coat lobe label").size(),
              1u)
        << messages(scene.warnings());
}

TEST_F(GltfLoaderTest, MisspeltLpeKeyIsAnErrorWithASuggestion) {
    GltfBuilder b = triangle_scene({{"extras", {{"lpe_lable", "x"}}}});
    const auto scene = load(b.gltf());
    ASSERT_FALSE(scene);
    ASSERT_EQ(scene.errors().size(), 1u) << messages(scene.errors());
    const Diagnostic& d = scene.errors()[0];
    EXPECT_EQ(d.kind, ErrorKind::UnknownName);
    EXPECT_NE(d.message.find("nodes[0].extras: unknown key 'lpe_lable'"), std::string::npos);
    ASSERT_FALSE(d.notes.empty());
    EXPECT_EQ(d.notes[0], "did you mean 'lpe_label'?");
}

TEST_F(GltfLoaderTest, LabelOfTheWrongTypeIsAnError) {
    GltfBuilder b = triangle_scene({{"extras", {{"lpe_label", {1, 2}}}}});
    const auto scene = load(b.gltf());
    ASSERT_FALSE(scene);
    EXPECT_EQ(containing(scene.errors(), "nodes[0].extras.lpe_label: expected a string or a number")
                  .size(),
              1u);
}

// --- Materials -----------------------------------------------------------------------------

TEST_F(GltfLoaderTest, PrimitiveWithoutMaterialGetsTheGltfDefault) {
    const auto scene = load(triangle_scene().gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    ASSERT_EQ(scene->materials.size(), 1u);
    const Material& m = scene->materials[0];
    EXPECT_EQ(scene->meshes[0].material, 0);
    EXPECT_RGB(m.base_color, 1, 1, 1);
    EXPECT_FLOAT_EQ(m.metallic, 1.0f);
    EXPECT_FLOAT_EQ(m.roughness, 1.0f);
    EXPECT_FLOAT_EQ(m.specular, 1.0f);
    EXPECT_FLOAT_EQ(m.ior, 1.5f);
    EXPECT_FLOAT_EQ(m.transmission, 0.0f);
    EXPECT_TRUE(m.emission.is_black());
    EXPECT_TRUE(m.label.empty());
}

TEST_F(GltfLoaderTest, CoreMaterialFields) {
    GltfBuilder b = triangle_scene();
    b.add_material(
        {{"pbrMetallicRoughness",
          {{"baseColorFactor", {0.5, 0.25, 0.125, 0.5}},
           {"metallicFactor", 0.3},
           {"roughnessFactor", 0.7}}},
         {"emissiveFactor", {1, 0.5, 0}},
         {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 4}}}}},
         {"doubleSided", true}});
    b.add_material(json::object());
    b.doc["meshes"][0]["primitives"][0]["material"] = 0;
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    ASSERT_EQ(scene->materials.size(), 2u);  // no default: every primitive has one
    const Material& m = scene->materials[0];
    EXPECT_RGB(m.base_color, 0.5f, 0.25f, 0.125f);
    EXPECT_FLOAT_EQ(m.metallic, 0.3f);
    EXPECT_FLOAT_EQ(m.roughness, 0.7f);
    EXPECT_RGB(m.emission, 4, 2, 0);
    EXPECT_TRUE(m.double_sided);
    EXPECT_EQ(m.base_color_texture, -1);
    // An empty material is the glTF default too.
    EXPECT_RGB(scene->materials[1].base_color, 1, 1, 1);
    EXPECT_FLOAT_EQ(scene->materials[1].metallic, 1.0f);
    EXPECT_FALSE(scene->materials[1].double_sided);
}

TEST_F(GltfLoaderTest, EveryMaterialExtensionField) {
    GltfBuilder b = triangle_scene();
    b.add_material({{"extensions",
                     {{"KHR_materials_specular",
                       {{"specularFactor", 0.5}, {"specularColorFactor", {0.9, 0.8, 0.7}}}},
                      {"KHR_materials_ior", {{"ior", 1.33}}},
                      {"KHR_materials_transmission", {{"transmissionFactor", 0.75}}},
                      {"KHR_materials_volume",
                       {{"thicknessFactor", 0.1},
                        {"attenuationColor", {0.5, 0.6, 0.7}},
                        {"attenuationDistance", 2.5}}},
                      {"KHR_materials_diffuse_transmission",
                       {{"diffuseTransmissionFactor", 0.4},
                        {"diffuseTransmissionColorFactor", {0.3, 0.2, 0.1}}}},
                      {"KHR_materials_clearcoat",
                       {{"clearcoatFactor", 0.6}, {"clearcoatRoughnessFactor", 0.2}}},
                      {"KHR_materials_sheen",
                       {{"sheenColorFactor", {0.1, 0.2, 0.3}}, {"sheenRoughnessFactor", 0.8}}}}}});
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    const Material& m = scene->materials[0];
    EXPECT_FLOAT_EQ(m.specular, 0.5f);
    EXPECT_RGB(m.specular_color, 0.9f, 0.8f, 0.7f);
    EXPECT_FLOAT_EQ(m.ior, 1.33f);
    EXPECT_FLOAT_EQ(m.transmission, 0.75f);
    EXPECT_FALSE(m.thin_walled);
    EXPECT_RGB(m.attenuation_color, 0.5f, 0.6f, 0.7f);
    EXPECT_FLOAT_EQ(m.attenuation_distance, 2.5f);
    EXPECT_FLOAT_EQ(m.diffuse_transmission, 0.4f);
    EXPECT_RGB(m.diffuse_transmission_color, 0.3f, 0.2f, 0.1f);
    EXPECT_FLOAT_EQ(m.clearcoat, 0.6f);
    EXPECT_FLOAT_EQ(m.clearcoat_roughness, 0.2f);
    EXPECT_RGB(m.sheen_color, 0.1f, 0.2f, 0.3f);
    EXPECT_FLOAT_EQ(m.sheen_roughness, 0.8f);
    EXPECT_TRUE(scene.warnings().empty()) << messages(scene.warnings());
}

TEST_F(GltfLoaderTest, EmptyExtensionsKeepTheSpecDefaults) {
    GltfBuilder b = triangle_scene();
    json extensions = json::object();
    for (const char* name :
         {"KHR_materials_emissive_strength", "KHR_materials_specular", "KHR_materials_ior",
          "KHR_materials_transmission", "KHR_materials_volume",
          "KHR_materials_diffuse_transmission", "KHR_materials_clearcoat", "KHR_materials_sheen"}) {
        extensions[name] = {{"extras", {{"x", 1}}}};
    }
    b.add_material({{"emissiveFactor", {0.5, 0.5, 0.5}}, {"extensions", extensions}});
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    const Material& m = scene->materials[0];
    EXPECT_RGB(m.emission, 0.5f, 0.5f, 0.5f);
    EXPECT_FLOAT_EQ(m.specular, 1.0f);
    EXPECT_RGB(m.specular_color, 1, 1, 1);
    EXPECT_FLOAT_EQ(m.ior, 1.5f);
    EXPECT_FLOAT_EQ(m.transmission, 0.0f);
    EXPECT_TRUE(m.thin_walled);
    EXPECT_FLOAT_EQ(m.attenuation_distance, 0.0f);  // infinitely far: no absorption
    EXPECT_RGB(m.attenuation_color, 1, 1, 1);
    EXPECT_FLOAT_EQ(m.diffuse_transmission, 0.0f);
    EXPECT_RGB(m.diffuse_transmission_color, 1, 1, 1);
    EXPECT_FLOAT_EQ(m.clearcoat, 0.0f);
    EXPECT_TRUE(m.sheen_color.is_black());
    EXPECT_TRUE(scene.warnings().empty()) << messages(scene.warnings());
}

TEST_F(GltfLoaderTest, IgnoredTexturesWarnOnceEach) {
    GltfBuilder b = triangle_scene();
    const json ignored = {
        {"normalTexture", {{"index", 0}}},
        {"occlusionTexture", {{"index", 0}}},
        {"pbrMetallicRoughness", {{"metallicRoughnessTexture", {{"index", 0}}}}},
        {"extensions", {{"KHR_materials_clearcoat", {{"clearcoatTexture", {{"index", 0}}}}}}}};
    b.add_material(ignored);
    b.add_material(ignored);
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    for (const char* what : {"normalTexture is ignored", "occlusionTexture is ignored",
                             "metallicRoughnessTexture is ignored",
                             "KHR_materials_clearcoat clearcoatTexture is ignored"}) {
        const auto found = containing(scene.warnings(), what);
        ASSERT_EQ(found.size(), 1u) << what << "\n" << messages(scene.warnings());
        ASSERT_EQ(found[0].notes.size(), 1u);
        EXPECT_EQ(found[0].notes[0], "and in 1 more place");
    }
    EXPECT_EQ(containing(scene.warnings(), path() + ": materials[0].normalTexture: ").size(), 1u);
}

TEST_F(GltfLoaderTest, AlphaModesWarnOncePerKind) {
    GltfBuilder b = triangle_scene();
    b.add_material({{"alphaMode", "MASK"}});
    b.add_material({{"alphaMode", "MASK"}});
    b.add_material({{"alphaMode", "BLEND"}});
    b.add_material({{"alphaMode", "OPAQUE"}});
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    EXPECT_EQ(containing(scene.warnings(), "alphaMode MASK is ignored").size(), 1u);
    EXPECT_EQ(containing(scene.warnings(), "alphaMode BLEND is ignored").size(), 1u);
}

TEST_F(GltfLoaderTest, MisspeltExtensionPropertyWarnsWithASuggestion) {
    GltfBuilder b = triangle_scene();
    b.add_material({{"extensions", {{"KHR_materials_clearcoat", {{"clearcoatFactr", 1}}}}}});
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    EXPECT_EQ(containing(scene.warnings(),
                         "KHR_materials_clearcoat.clearcoatFactr: unknown "
                         "property of KHR_materials_clearcoat; did you mean "
                         "'clearcoatFactor'?")
                  .size(),
              1u)
        << messages(scene.warnings());
}

TEST_F(GltfLoaderTest, OutOfRangeFactorIsClampedWithAWarning) {
    GltfBuilder b = triangle_scene();
    b.add_material({{"extensions", {{"KHR_materials_transmission", {{"transmissionFactor", 2}}}}}});
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    EXPECT_FLOAT_EQ(scene->materials[0].transmission, 1.0f);
    EXPECT_EQ(
        containing(scene.warnings(), "transmissionFactor: 2 is outside [0, 1]; using 1").size(), 1u)
        << messages(scene.warnings());
}

// --- Textures ------------------------------------------------------------------------------

TEST_F(GltfLoaderTest, ColourTexturesFromFilesAndDataUrisAreDecodedFromSrgb) {
    write_image("tex.png", 2, 1, 3, {128 / 255.0f, 0, 1, 1, 1, 1}, OIIO::TypeDesc::UINT8);
    const std::string png =
        "data:image/png;base64," + test::base64(test::read_bytes(path("tex.png")));
    GltfBuilder b = triangle_scene();
    b.doc["images"] = {{{"uri", "tex.png"}}, {{"uri", png}}};
    b.doc["textures"] = {{{"source", 0}}, {{"source", 1}}};
    b.add_material({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}},
                    {"emissiveTexture", {{"index", 1}}}});
    b.add_material({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}});
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    ASSERT_EQ(scene->textures.size(), 2u);  // the shared image is loaded once
    EXPECT_EQ(scene->materials[0].base_color_texture, 0);
    EXPECT_EQ(scene->materials[1].base_color_texture, 0);
    EXPECT_EQ(scene->materials[0].emissive_texture, 1);
    for (const auto& texture : scene->textures) {
        ASSERT_EQ(texture->width, 2);
        ASSERT_EQ(texture->channels, 3);  // stb's opaque alpha is dropped
        EXPECT_NEAR(texture->texels[0], srgb_to_linear(128 / 255.0f), 1e-6f);
        EXPECT_FLOAT_EQ(texture->texels[2], 1.0f);
        EXPECT_RGB(texture->sample(0.25f, 0.5f), srgb_to_linear(128 / 255.0f), 0, 1);
    }
}

TEST_F(GltfLoaderTest, GlbImageInABufferViewIsDecoded) {
    // A 16-bit PNG also checks stb's 16-bit path.
    write_image("tex16.png", 1, 1, 3, {0.5f, 0.25f, 1.0f}, OIIO::TypeDesc::UINT16);
    const std::vector<std::uint8_t> png = test::read_bytes(path("tex16.png"));
    GltfBuilder b = triangle_scene();
    const int view = b.add_view(png.data(), png.size());
    b.doc["images"] = {{{"bufferView", view}, {"mimeType", "image/png"}}};
    b.doc["textures"] = {{{"source", 0}}};
    b.add_material({{"emissiveTexture", {{"index", 0}}}});
    b.doc["meshes"][0]["primitives"][0]["material"] = 0;
    const std::vector<std::uint8_t> glb = b.glb();
    std::ofstream(path("tex.glb"), std::ios::binary)
        .write(reinterpret_cast<const char*>(glb.data()), static_cast<std::streamsize>(glb.size()));
    const auto scene = load_gltf(path("tex.glb"));
    ASSERT_TRUE(scene) << messages(scene.errors());
    ASSERT_EQ(scene->textures.size(), 1u);
    const float half = srgb_to_linear(32768 / 65535.0f);
    EXPECT_NEAR(scene->textures[0]->texels[0], half, 1e-5f);
    EXPECT_NEAR(scene->textures[0]->texels[2], 1.0f, 1e-6f);
    // The triangle has no TEXCOORD_0 for its texture.
    EXPECT_EQ(containing(scene.warnings(), "has no TEXCOORD_0").size(), 1u)
        << messages(scene.warnings());
}

TEST_F(GltfLoaderTest, GrayImagesBecomeRgbAndAlphaIsNotDecoded) {
    write_image("gray.png", 1, 1, 1, {128 / 255.0f}, OIIO::TypeDesc::UINT8);
    write_image("gray_alpha.png", 1, 1, 2, {1.0f, 128 / 255.0f}, OIIO::TypeDesc::UINT8);
    GltfBuilder b = triangle_scene();
    b.doc["images"] = {{{"uri", "gray.png"}}, {{"uri", "gray_alpha.png"}}};
    b.doc["textures"] = {{{"source", 0}}, {{"source", 1}}};
    b.add_material({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}},
                    {"emissiveTexture", {{"index", 1}}}});
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    ASSERT_EQ(scene->textures.size(), 2u);
    const Texture& gray = *scene->textures[0];
    ASSERT_EQ(gray.channels, 3);
    EXPECT_NEAR(gray.texels[1], srgb_to_linear(128 / 255.0f), 1e-6f);
    const Texture& gray_alpha = *scene->textures[1];
    ASSERT_EQ(gray_alpha.channels, 4);
    EXPECT_FLOAT_EQ(gray_alpha.texels[2], 1.0f);
    EXPECT_NEAR(gray_alpha.alpha(0.5f, 0.5f), 128 / 255.0f, 1e-6f);
}

TEST_F(GltfLoaderTest, MissingTextureFileIsAnErrorNamingIt) {
    GltfBuilder b = triangle_scene();
    b.doc["images"] = {{{"uri", "no%20such.png"}}};
    b.doc["textures"] = {{{"source", 0}}};
    b.add_material({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}});
    const auto scene = load(b.gltf());
    ASSERT_FALSE(scene);
    const auto found = containing(
        scene.errors(), path() + ": images[0].uri: cannot read '" + path("no such.png") + "'");
    EXPECT_EQ(found.size(), 1u) << messages(scene.errors());
}

TEST_F(GltfLoaderTest, TextureOnASecondUvSetIsIgnoredWithAWarning) {
    write_image("tex.png", 1, 1, 3, {1, 1, 1}, OIIO::TypeDesc::UINT8);
    GltfBuilder b = triangle_scene();
    b.doc["images"] = {{{"uri", "tex.png"}}};
    b.doc["textures"] = {{{"source", 0}}};
    b.add_material(
        {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}, {"texCoord", 1}}}}}});
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    EXPECT_EQ(scene->materials[0].base_color_texture, -1);
    EXPECT_EQ(containing(scene.warnings(), "baseColorTexture.texCoord: texCoord 1 is not supported")
                  .size(),
              1u)
        << messages(scene.warnings());
}

// --- Lights --------------------------------------------------------------------------------

TEST_F(GltfLoaderTest, PunctualLightsWithLabelsAndDirections) {
    GltfBuilder b = triangle_scene();
    b.doc["extensionsUsed"] = {"KHR_lights_punctual"};
    b.doc["extensions"]["KHR_lights_punctual"]["lights"] = {
        {{"type", "point"}, {"color", {1, 0.5, 0.25}}, {"intensity", 10}},
        {{"type", "spot"},
         {"intensity", 2},
         {"spot", {{"innerConeAngle", 0.2}, {"outerConeAngle", 0.4}}}},
        {{"type", "directional"}, {"intensity", 3}}};
    const float s = std::sqrt(0.5f);  // a quarter turn about -x: -z turns to -y
    const int point = b.add_node(
        {{"translation", {1, 2, 3}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}},
        false);
    const int spot = b.add_node({{"rotation", {-s, 0, 0, s}},
                                 {"extras", {{"lpe_label", "spot"}}},
                                 {"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}},
                                false);
    b.add_node({{"extras", {{"lpe_label", "keys"}}}, {"children", {point, spot}}});
    b.add_node({{"extensions", {{"KHR_lights_punctual", {{"light", 2}}}}}});
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    ASSERT_EQ(scene->lights.size(), 3u);
    const PunctualLight& p = scene->lights[0];
    EXPECT_EQ(p.type, LightType::Point);
    EXPECT_EQ(p.label, "keys");
    EXPECT_VEC3(p.position, 1, 2, 3);
    EXPECT_RGB(p.intensity, 10, 5, 2.5f);
    const PunctualLight& sp = scene->lights[1];
    EXPECT_EQ(sp.type, LightType::Spot);
    EXPECT_EQ(sp.label, "spot");
    EXPECT_VEC3(sp.direction, 0, -1, 0);
    EXPECT_NEAR(sp.cos_inner, std::cos(0.2f), kEps);
    EXPECT_NEAR(sp.cos_outer, std::cos(0.4f), kEps);
    const PunctualLight& d = scene->lights[2];
    EXPECT_EQ(d.type, LightType::Directional);
    EXPECT_EQ(d.label, "");
    EXPECT_VEC3(d.direction, 0, 0, -1);
    EXPECT_RGB(d.intensity, 3, 3, 3);
    EXPECT_TRUE(scene.warnings().empty()) << messages(scene.warnings());
}

TEST_F(GltfLoaderTest, LightRangeWarnsAndBadLightIndexIsAnError) {
    GltfBuilder b = triangle_scene();
    b.doc["extensions"]["KHR_lights_punctual"]["lights"] = {{{"type", "point"}, {"range", 5}}};
    b.add_node({{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    EXPECT_EQ(containing(scene.warnings(), "light range is ignored").size(), 1u);

    b.add_node({{"extensions", {{"KHR_lights_punctual", {{"light", 3}}}}}});
    scene = load(b.gltf());
    ASSERT_FALSE(scene);
    EXPECT_EQ(containing(scene.errors(),
                         "nodes[3].extensions.KHR_lights_punctual.light: light 3 "
                         "does not exist (the file has 1)")
                  .size(),
              1u)
        << messages(scene.errors());
}

// --- Cameras -------------------------------------------------------------------------------

GltfBuilder two_camera_scene() {
    GltfBuilder b;
    b.add_node({{"mesh", b.add_triangle()}});
    const int child =
        b.add_node({{"name", "Child"}, {"camera", b.add_camera("persp_a", 0.5)}}, false);
    b.add_node({{"name", "Rig"}, {"children", {child}}});
    b.add_node(
        {{"name", "Main"}, {"camera", b.add_camera("persp_b", 0.9)}, {"translation", {0, 0, 5}}});
    return b;
}

TEST_F(GltfLoaderTest, FirstCameraInTraversalOrderIsTheDefault) {
    const auto scene = load(two_camera_scene().gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    EXPECT_EQ(scene->camera.name, "Child");
    EXPECT_FLOAT_EQ(scene->camera.yfov, 0.5f);
}

TEST_F(GltfLoaderTest, CameraIsChosenByNodeOrCameraName) {
    for (const char* name : {"Main", "persp_b"}) {
        LoadOptions options;
        options.camera = name;
        const auto scene = load(two_camera_scene().gltf(), options);
        ASSERT_TRUE(scene) << messages(scene.errors());
        EXPECT_EQ(scene->camera.name, "Main");
        EXPECT_FLOAT_EQ(scene->camera.yfov, 0.9f);
        EXPECT_FLOAT_EQ(scene->camera.world_from_camera.m[2][3], 5.0f);
    }
}

TEST_F(GltfLoaderTest, UnknownCameraNameListsTheCameras) {
    LoadOptions options;
    options.camera = "Mian";
    const auto scene = load(two_camera_scene().gltf(), options);
    ASSERT_FALSE(scene);
    ASSERT_EQ(scene.errors().size(), 1u);
    const Diagnostic& d = scene.errors()[0];
    EXPECT_EQ(d.kind, ErrorKind::UnknownName);
    EXPECT_EQ(d.message, path() + ": no camera named 'Mian'");
    ASSERT_EQ(d.notes.size(), 2u);
    EXPECT_EQ(d.notes[0], "did you mean 'Main'?");
    EXPECT_EQ(d.notes[1], "the cameras are: 'Child', 'persp_a', 'Main', 'persp_b'");
}

TEST_F(GltfLoaderTest, SceneWithoutACameraIsAnError) {
    GltfBuilder b;
    b.add_node({{"mesh", b.add_triangle()}});
    auto scene = load(b.gltf());
    ASSERT_FALSE(scene);
    ASSERT_EQ(scene.errors().size(), 1u);
    EXPECT_EQ(scene.errors()[0].message, path() + ": the scene has no camera");
    EXPECT_FALSE(scene.errors()[0].notes.empty());

    b.add_camera();  // defined but used by no node
    scene = load(b.gltf());
    ASSERT_FALSE(scene);
    EXPECT_NE(scene.errors()[0].notes[0].find("no node of scenes[0] uses one"), std::string::npos);
}

TEST_F(GltfLoaderTest, OrthographicCameraIsAnError) {
    GltfBuilder b = triangle_scene();
    b.doc["cameras"][0] = {
        {"type", "orthographic"},
        {"name", "top"},
        {"orthographic", {{"xmag", 1}, {"ymag", 1}, {"znear", 0.1}, {"zfar", 10}}}};
    const auto scene = load(b.gltf());
    ASSERT_FALSE(scene);
    EXPECT_EQ(scene.errors()[0].message,
              path() + ": cameras[0]: camera 'top' is orthographic; only perspective cameras are "
                       "supported");
}

// --- Environment ---------------------------------------------------------------------------

TEST_F(GltfLoaderTest, ConstantEnvironmentFromSceneExtras) {
    GltfBuilder b = triangle_scene();
    b.doc["scenes"][0]["extras"]["lpe_environment"] = {{"color", {0.1, 0.2, 0.3}},
                                                       {"intensity", 2}};
    b.doc["asset"]["extras"]["lpe_environment"] = {{"color", {1, 1, 1}}};
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    EXPECT_TRUE(scene->environment.present());
    EXPECT_RGB(scene->environment.color, 0.1f, 0.2f, 0.3f);
    EXPECT_FLOAT_EQ(scene->environment.intensity, 2.0f);
    EXPECT_EQ(scene->environment.image, nullptr);
    EXPECT_EQ(containing(scene.warnings(), "asset.extras.lpe_environment: ignored").size(), 1u);
}

TEST_F(GltfLoaderTest, EnvironmentFromTheFileOrAssetExtras) {
    GltfBuilder b = triangle_scene();
    b.doc["asset"]["extras"]["lpe_environment"] = {{"color", {0.5, 0.5, 0.5}}};
    auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    EXPECT_RGB(scene->environment.color, 0.5f, 0.5f, 0.5f);

    b.doc["extras"]["lpe_environment"] = {{"color", {0.25, 0.25, 0.25}}};
    scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    EXPECT_RGB(scene->environment.color, 0.25f, 0.25f, 0.25f);
}

TEST_F(GltfLoaderTest, ImageEnvironmentIsReadLinear) {
    write_image("sky.exr", 2, 1, 3, {0.5f, 2.0f, 4.0f, 8.0f, 0.25f, 0.0f}, OIIO::TypeDesc::FLOAT);
    GltfBuilder b = triangle_scene();
    b.doc["scenes"][0]["extras"]["lpe_environment"] = {{"image", "sky.exr"}, {"intensity", 1.5}};
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    const auto& image = scene->environment.image;
    ASSERT_NE(image, nullptr);
    EXPECT_EQ(image->width, 2);
    EXPECT_EQ(image->height, 1);
    EXPECT_EQ(image->texels, (std::vector<float>{0.5f, 2.0f, 4.0f, 8.0f, 0.25f, 0.0f}));
    EXPECT_FLOAT_EQ(scene->environment.intensity, 1.5f);
    EXPECT_TRUE(scene->environment.present());
}

TEST_F(GltfLoaderTest, MissingEnvironmentImageIsAnErrorNamingThePath) {
    GltfBuilder b = triangle_scene();
    b.doc["scenes"][0]["extras"]["lpe_environment"] = {{"image", "missing.hdr"}};
    const auto scene = load(b.gltf());
    ASSERT_FALSE(scene);
    ASSERT_EQ(scene.errors().size(), 1u) << messages(scene.errors());
    EXPECT_EQ(scene.errors()[0].message.rfind(path()
                                                  + ": scenes[0].extras.lpe_environment.image: "
                                                    "cannot read '"
                                                  + path("missing.hdr") + "'",
                                              0),
              0u)
        << scene.errors()[0].message;
}

TEST_F(GltfLoaderTest, UnknownEnvironmentKeyIsAnError) {
    GltfBuilder b = triangle_scene();
    b.doc["scenes"][0]["extras"]["lpe_environment"] = {{"colour", {1, 1, 1}}};
    const auto scene = load(b.gltf());
    ASSERT_FALSE(scene);
    ASSERT_FALSE(scene.errors()[0].notes.empty());
    EXPECT_EQ(scene.errors()[0].notes[0], "did you mean 'color'?");
}

// --- Extensions and unsupported features ---------------------------------------------------

TEST_F(GltfLoaderTest, UnsupportedExtensionWarnsOnce) {
    GltfBuilder b = triangle_scene();
    b.doc["extensionsUsed"] = {"KHR_materials_iridescence"};
    b.add_material({{"extensions", {{"KHR_materials_iridescence", {{"iridescenceFactor", 1}}}}}});
    b.add_material({{"extensions", {{"KHR_materials_iridescence", {{"iridescenceFactor", 1}}}}}});
    b.add_material({{"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 1}}}}});
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    const auto found = containing(scene.warnings(),
                                  "extension KHR_materials_iridescence is not "
                                  "supported and is ignored");
    EXPECT_EQ(found.size(), 1u) << messages(scene.warnings());
}

TEST_F(GltfLoaderTest, TextureTransformWarnsEvenWhenNotListed) {
    write_image("tex.png", 1, 1, 3, {1, 1, 1}, OIIO::TypeDesc::UINT8);
    GltfBuilder b = triangle_scene();
    b.doc["images"] = {{{"uri", "tex.png"}}};
    b.doc["textures"] = {{{"source", 0}}};
    b.add_material(
        {{"pbrMetallicRoughness",
          {{"baseColorTexture",
            {{"index", 0}, {"extensions", {{"KHR_texture_transform", {{"scale", {2, 2}}}}}}}}}}});
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    EXPECT_EQ(
        containing(scene.warnings(), "extension KHR_texture_transform is not supported").size(), 1u)
        << messages(scene.warnings());
}

TEST_F(GltfLoaderTest, RequiredUnsupportedExtensionIsAnError) {
    GltfBuilder b = triangle_scene();
    b.doc["extensionsUsed"] = {"KHR_materials_ior", "KHR_draco_mesh_compression"};
    b.doc["extensionsRequired"] = {"KHR_materials_ior", "KHR_draco_mesh_compression"};
    const auto scene = load(b.gltf());
    ASSERT_FALSE(scene);
    ASSERT_EQ(scene.errors().size(), 1u) << messages(scene.errors());
    EXPECT_EQ(scene.errors()[0].message,
              path() + ": extensionsRequired[1]: extension KHR_draco_mesh_compression is required "
                       "by the file but not supported");
}

TEST_F(GltfLoaderTest, AnimationsSkinsAndMorphTargetsAreNamed) {
    GltfBuilder b = triangle_scene();
    b.doc["meshes"][0]["primitives"][0]["targets"] = {{{"POSITION", 1}}};
    b.doc["animations"] = {
        {{"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}}}},
         {"samplers", {{{"input", 1}, {"output", 1}}}}}};
    b.doc["skins"] = {{{"joints", {0}}}};
    const auto scene = load(b.gltf());
    ASSERT_TRUE(scene) << messages(scene.errors());
    for (const char* what :
         {"animations are ignored", "skins are ignored", "morph targets are ignored"}) {
        EXPECT_EQ(containing(scene.warnings(), what).size(), 1u) << what << "\n"
                                                                 << messages(scene.warnings());
    }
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
