// Unit tests of load_gltf() on the rest of the scene: punctual lights, camera choice, the
// environment, and unsupported extensions and features.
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

}  // namespace
}  // namespace lpe::render
