// Light path events on hand-built scenes where the answer is known: which AOVs must be black
// and which must carry the light.
#include "test_scenes.h"

#include "render/renderer.h"

#include <gtest/gtest.h>

namespace lpe::render {
namespace {

struct Aov {
    const char* expression;
    bool lit;  ///< must carry light (mean > 0); otherwise must be exactly black
};

// Renders and checks each AOV is black or not, as stated.
void check_events(const Scene& scene, const std::vector<Aov>& expectations, const char* what) {
    std::vector<AovRequest> requests;
    for (const Aov& a : expectations) {
        requests.push_back({a.expression, CompiledExpression::compile(a.expression).value()});
    }
    RenderSettings s;
    s.width = s.height = 16;
    s.sample_end = 16;
    s.max_depth = 8;
    Expected<RenderedFrame> frame = render(scene, s, requests, {});
    ASSERT_TRUE(frame.has_value());
    for (std::size_t i = 0; i < expectations.size(); ++i) {
        double sum = 0;
        for (const Rgb& v : frame->aovs[i]) {
            sum += double(v.r + v.g + v.b);
        }
        if (expectations[i].lit) {
            EXPECT_GT(sum, 0.0) << what << ": " << expectations[i].expression
                                << " should carry light";
        } else {
            EXPECT_EQ(sum, 0.0) << what << ": " << expectations[i].expression << " should be black";
        }
    }
}

// A light quad at z = -2 facing +z towards the camera at the origin, filling the view.
Scene light_ahead() {
    Scene scene;
    scene.materials.push_back(testing::emitter(Rgb(5.0f), true));
    scene.meshes.push_back(testing::make_quad({-2, -2, -2}, {4, 0, 0}, {0, 4, 0}, 0, "key"));
    scene.camera = testing::look_at({0, 0, 0}, {0, 0, -1}, 0.5f);
    return scene;
}

TEST(EventsTest, LightSeenDirectly) {
    check_events(light_ahead(),
                 {{"CL", true},
                  {"C.'key'", true},
                  {"C<L'key'>", true},
                  {"C.+L", false},
                  {"CO", false},
                  {"CB", false},
                  {"C.[^'key']", false},
                  // A label right after C qualifies the camera, which carries none.
                  {"C'key'", false}},
                 "light seen directly");
}

TEST(EventsTest, EmissiveObjectIsAnOEvent) {
    Scene scene = light_ahead();
    scene.materials[0].is_light = false;
    scene.materials[0].label = "glow";
    check_events(scene, {{"CO", true}, {"C<O'mglow'>", true}, {"CL", false}}, "emissive object");
}

// The camera looks down -z at a mirror; the light is behind the camera, facing the mirror.
Scene seen_in(const Material& surface, const char* label) {
    Scene scene;
    scene.materials.push_back(testing::emitter(Rgb(5.0f), true));
    scene.materials.push_back(surface);
    scene.meshes.push_back(
        testing::make_quad({-3, -3, 1}, {0, 6, 0}, {6, 0, 0}, 0, "key"));  // faces -z
    scene.meshes.push_back(testing::make_quad({-2, -2, -2}, {4, 0, 0}, {0, 4, 0}, 1, label));
    scene.camera = testing::look_at({0, 0, 0}, {0, 0, -1}, 0.5f);
    return scene;
}

TEST(EventsTest, LightSeenInAMirror) {
    Material mirror;
    mirror.base_color = Rgb(1.0f);
    mirror.metallic = 1;
    mirror.roughness = 0;
    check_events(seen_in(mirror, "mirror"),
                 {{"C<RS>L", true},
                  {"C<RS'mirror'>L", true},
                  {"CL", false},
                  {"C<RG>L", false},
                  {"C<RD>.*", false},
                  {"CT.*", false}},
                 "mirror");
}

TEST(EventsTest, LightReflectedOffACoat) {
    Material coated = testing::diffuse(0.5f);
    coated.clearcoat = 1;
    coated.clearcoat_roughness = 0;
    coated.label = "paint";
    check_events(seen_in(coated, "panel"),
                 {{"C<R[GS]'mcoat'>L", true},
                  {"C<RS'mcoat''mpaint''panel'>L", true},
                  {"C<RD>L", true},
                  {"C<RD'mcoat'>L", false},
                  {"C<R[GS]'msheen'>L", false},
                  {"C<RG>L", false}},
                 "coat");
}

TEST(EventsTest, SheenIsGlossyWithItsLobeLabel) {
    Material velvet = testing::diffuse(0.5f);
    velvet.sheen_color = Rgb(1.0f);
    velvet.sheen_roughness = 0.5f;
    check_events(seen_in(velvet, "cloth"),
                 {{"C<RG'msheen'>L", true}, {"C<RD>L", true}, {"C<R.'mcoat'>L", false}}, "sheen");
}

// Glass between the camera and a light quad facing the camera.
Scene behind_glass(bool thin) {
    Scene scene = light_ahead();
    Material glass;
    glass.base_color = Rgb(1.0f);
    glass.transmission = 1;
    glass.roughness = 0;
    glass.thin_walled = thin;
    scene.materials.push_back(glass);
    if (thin) {
        scene.meshes.push_back(testing::make_quad({-1, -1, -1}, {2, 0, 0}, {0, 2, 0}, 1, "pane"));
    } else {
        // A closed box from z = -1.5 to -0.5, wide enough to fill the view.
        Mesh box;
        box.material = 1;
        box.object_label = "cube";
        const float x0 = -1, x1 = 1, y0 = -1, y1 = 1, z0 = -1.5f, z1 = -0.5f;
        box.positions = {{x0, y0, z0}, {x1, y0, z0}, {x1, y1, z0}, {x0, y1, z0},
                         {x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}};
        // Outward-facing, counter-clockwise from outside.
        box.indices = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                       3, 7, 6, 3, 6, 2, 0, 4, 7, 0, 7, 3, 1, 2, 6, 1, 6, 5};
        scene.meshes.push_back(box);
    }
    return scene;
}

TEST(EventsTest, LightSeenThroughAThinPane) {
    check_events(behind_glass(true),
                 {{"C<TS>L", true},
                  {"C<TS'pane'>L", true},
                  {"C<TS><TS>L", false},
                  {"CL", false},
                  {"C<T[GS]>+<RD>L", false}},
                 "thin pane");
}

TEST(EventsTest, LightSeenThroughASolidCube) {
    check_events(behind_glass(false),
                 {{"C<TS><TS>L", true},
                  {"C<TS'cube'><TS'cube'>L", true},
                  {"C<TS>L", false},
                  {"CL", false},
                  {"C<T[GS]>+L", true}},
                 "solid cube");
}

TEST(EventsTest, DiffuseTransmissionIsTD) {
    Scene scene = light_ahead();
    Material leaf = testing::diffuse(0.2f);
    leaf.diffuse_transmission = 1;
    scene.materials.push_back(leaf);
    scene.meshes.push_back(testing::make_quad({-1, -1, -1}, {2, 0, 0}, {0, 2, 0}, 1, "leaf"));
    check_events(scene, {{"C<TD>L", true}, {"C<TD>+L", true}, {"C<RD>L", false}, {"CL", false}},
                 "translucent leaf");
}

// A translucent leaf at z = -1 facing the camera, its vertex normals all `shading_normal`, and a
// light quad below it facing up, spanning z in [z0, z1]: in front of the leaf for z0 > -1, behind
// it for z1 < -1. The camera does not see the light.
Scene leaf_lit_from_below(Vec3 shading_normal, float z0, float z1) {
    Scene scene;
    scene.materials.push_back(testing::emitter(Rgb(5.0f), true));
    Material leaf = testing::diffuse(0.5f);
    leaf.diffuse_transmission = 0.5f;
    scene.materials.push_back(leaf);
    scene.meshes.push_back(testing::make_quad({-2, -3, z0}, {0, 0, z1 - z0}, {4, 0, 0}, 0, "key"));
    Mesh quad = testing::make_quad({-1, -1, -1}, {2, 0, 0}, {0, 2, 0}, 1, "leaf");
    quad.normals.assign(quad.positions.size(), normalize(shading_normal));
    scene.meshes.push_back(quad);
    scene.camera = testing::look_at({0, 0, 0}, {0, 0, -1}, 0.5f);
    return scene;
}

TEST(EventsTest, ShadingNormalsDoNotMoveALightToTheOtherSide) {
    // Flat normals: a light in front reflects (RD), a light behind transmits (TD).
    check_events(leaf_lit_from_below({0, 0, 1}, -0.9f, 0), {{"C<RD>L", true}, {"C<TD>L", false}},
                 "light in front, flat normals");
    check_events(leaf_lit_from_below({0, 0, 1}, -2, -1.1f), {{"C<TD>L", true}, {"C<RD>L", false}},
                 "light behind, flat normals");
    // Normals leaning so far that the shading hemisphere puts each light on the other side. The
    // shadow ray still reaches the light, on the side the geometry says: without the geometric
    // side test the light in front came out as C<TD>L and the light behind as C<RD>L.
    check_events(leaf_lit_from_below({0, 0.95f, 0.31f}, -0.9f, 0),
                 {{"C<TD>L", false}, {"C<RD>L", false}}, "light in front, normals leaning up");
    check_events(leaf_lit_from_below({0, -0.95f, 0.31f}, -2, -1.1f),
                 {{"C<RD>L", false}, {"C<TD>L", false}}, "light behind, normals leaning down");
}

TEST(EventsTest, DataLayersDescribeTheFirstHit) {
    Scene scene = light_ahead();
    scene.materials[0].base_color = Rgb(0.25f, 0.5f, 0.75f);
    RenderSettings s;
    s.width = s.height = 8;
    s.sample_end = 4;
    Expected<RenderedFrame> f = render(scene, s, {}, {});
    ASSERT_TRUE(f.has_value());
    for (std::size_t p = 0; p < f->depth.size(); ++p) {
        ASSERT_EQ(f->alpha[p], 4.0f);
        EXPECT_NEAR(f->depth[p] / 4, 2.0f, 1e-4f);  // the quad is 2 units down the view axis
        EXPECT_NEAR(f->normal[p].z / 4, 1.0f, 1e-6f);
        EXPECT_NEAR(f->albedo[p].b / 4, 0.75f, 1e-6f);
    }
    EXPECT_GT(f->rays, 0u);
}

}  // namespace
}  // namespace lpe::render
