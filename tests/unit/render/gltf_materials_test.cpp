// Unit tests of load_gltf() on labels, materials and textures: inheritance, reserved labels,
// collisions, every material extension field and sRGB texture decoding.
#include "gltf_test_util.h"

#include "render/gltf_loader.h"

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

TEST_F(GltfLoaderTest, LabelOnMeshDataIsAnErrorSayingWhereItGoes) {
    GltfBuilder b = triangle_scene();
    b.doc["meshes"][0]["extras"]["lpe_label"] = "hero";
    b.doc["nodes"][0]["extras"]["lpe_light"] = true;
    const auto scene = load(b.gltf());
    ASSERT_FALSE(scene);
    const auto mesh = containing(scene.errors(), "meshes[0].extras: 'lpe_label' is not read here");
    ASSERT_EQ(mesh.size(), 1u) << messages(scene.errors());
    EXPECT_EQ(mesh[0].notes,
              (std::vector<std::string>{"lpe_label is read from nodes (in Blender, Object custom "
                                        "properties) and materials"}));
    EXPECT_EQ(containing(scene.errors(), "nodes[0].extras: 'lpe_light' is not read here").size(),
              1u);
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

}  // namespace
}  // namespace lpe::render
