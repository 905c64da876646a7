// The method limits against the renderer itself: in the room (a point light 'fill', an area
// light 'key', glass, an emissive object, an environment), an AOV made of one limit's paths is
// exactly black with every integrator the limit names, and carries light with the others; the
// check over the scene's kinds says the same before rendering. Also: the scene's kinds hold
// only lobes SurfaceBsdf can choose.
#include "render/method_limits.h"

#include "test_scenes.h"

#include "lpe/path_notation.h"
#include "render/bsdf.h"
#include "render/events.h"
#include "render/rng.h"

#include <gtest/gtest.h>

namespace lpe::render {
namespace {

// Each limit written as an expression over the room: its one delta light is 'fill', its one
// area light 'key'. `S` is <[RT]S>, `N` is <[RT][DG]> (the room has no V and no s).
struct LimitAov {
    MethodLimit limit;
    const char* expression;
};
const LimitAov kLimitAovs[] = {
    {MethodLimit::DeltaLightUnseen, "C<[RT]S>*<L'fill'>"},
    {MethodLimit::DeltaCaustic, "C.*<[RT][DG]><[RT]S>+<L'fill'>"},
    {MethodLimit::DeltaLightNotHit, "C.*<[RT][DG]><L'fill'>"},
    {MethodLimit::ObjectNotSampled, "C.+O"},
    {MethodLimit::SingularToEmitter, "C.*<[RT]S>(<L'key'>|B)"},
};

bool limited(IntegratorKind integrator, MethodLimit limit) {
    for (MethodLimit l : method_limits(estimator_of(integrator))) {
        if (l == limit) {
            return true;
        }
    }
    return false;
}

std::vector<AovRequest> limit_aovs() {
    std::vector<AovRequest> out;
    for (const LimitAov& a : kLimitAovs) {
        out.push_back({std::string(method_limit_text(a.limit).paths),
                       CompiledExpression::compile(a.expression).value()});
    }
    return out;
}

TEST(MethodLimitsRenderTest, LimitedPathsAreBlackInTheRender) {
    const Scene scene = testing::make_room();
    const std::vector<AovRequest> aovs = limit_aovs();
    for (IntegratorKind integrator :
         {IntegratorKind::Mis, IntegratorKind::Bsdf, IntegratorKind::Light}) {
        RenderSettings s = testing::small_room_settings();
        s.sample_end = 32;
        s.integrator = integrator;
        const Expected<RenderedFrame> frame = render(scene, s, aovs, {});
        ASSERT_TRUE(frame.has_value());
        const Expected<MethodReport> report = check_method_limits(scene, integrator, aovs);
        ASSERT_TRUE(report.has_value());
        for (std::size_t a = 0; a < aovs.size(); ++a) {
            double sum = 0;
            for (const Rgb& v : frame->aovs[a]) {
                sum += double(v.average());
            }
            const std::string what =
                std::string(integrator_name(integrator)) + ": " + kLimitAovs[a].expression;
            if (limited(integrator, kLimitAovs[a].limit)) {
                EXPECT_EQ(sum, 0.0) << what << " should be structurally black";
                EXPECT_TRUE(report->entirely_black_aov(a)) << what;
            } else {
                EXPECT_GT(sum, 0.0) << what << " should carry light";
                EXPECT_FALSE(report->entirely_black_aov(a)) << what;
            }
        }
    }
}

TEST(MethodLimitsRenderTest, WitnessesUseTheSceneKinds) {
    const Scene scene = testing::make_room();
    std::vector<AovRequest> aovs;
    aovs.push_back({"lighting", CompiledExpression::compile("C<RD>L").value()});
    aovs.push_back({"glass", CompiledExpression::compile("C<TS>.+").value()});
    const Expected<MethodReport> bsdf = check_method_limits(scene, IntegratorKind::Bsdf, aovs);
    ASSERT_TRUE(bsdf.has_value());
    ASSERT_GE(bsdf->failures.size(), 1u);
    EXPECT_EQ(bsdf->failures[0].aov, 0u);
    EXPECT_EQ(bsdf->failures[0].limit, MethodLimit::DeltaLightNotHit);
    // The simplest diffuse vertex is the unlabelled sheen sphere's.
    EXPECT_EQ(format_path(bsdf->failures[0].witness), "C R:D L:o=fill:delta");
    EXPECT_TRUE(bsdf->entirely_black.empty());  // the key light is still found
    // Through the (unlabelled) glass sphere the camera sees the fill light directly, or by a
    // caustic off the glass sphere's own mirror-like reflection: no integrator samples either.
    const Expected<MethodReport> mis = check_method_limits(scene, IntegratorKind::Mis, aovs);
    ASSERT_TRUE(mis.has_value());
    ASSERT_EQ(mis->failures.size(), 2u);
    EXPECT_EQ(mis->failures[0].aov, 1u);
    EXPECT_EQ(format_path(mis->failures[0].witness), "C T:S L:o=fill:delta");
    EXPECT_EQ(format_path(mis->failures[1].witness), "C T:S R:D R:S L:o=fill:delta");
}

// A scene lit by point lights alone renders black with bsdf: the beauty itself is reported.
TEST(MethodLimitsRenderTest, BeautyEntirelyBlackWithBsdfAndPointLights) {
    Scene scene = testing::make_room();
    scene.materials[2].emission = Rgb(0.0f);  // the key light off
    scene.materials[7].emission = Rgb(0.0f);  // the emissive object off
    scene.environment.color = Rgb(0.0f);
    std::vector<AovRequest> beauty{{"beauty", CompiledExpression::compile("C.*").value()}};
    const Expected<MethodReport> report = check_method_limits(scene, IntegratorKind::Bsdf, beauty);
    ASSERT_TRUE(report.has_value());
    EXPECT_EQ(report->entirely_black, std::vector<std::size_t>{0});
    RenderSettings s = testing::small_room_settings();
    s.integrator = IntegratorKind::Bsdf;
    const RenderedFrame frame = render(scene, s, {}, {}).value();
    for (const Rgb& v : frame.beauty) {
        ASSERT_TRUE(v.is_black());
    }
    const Expected<MethodReport> mis = check_method_limits(scene, IntegratorKind::Mis, beauty);
    EXPECT_TRUE(mis->entirely_black.empty());
}

// The event table leaves out lobes a material cannot scatter through, so it must never leave
// out one SurfaceBsdf can choose: materials over the edges of every factor, at many angles.
TEST(MethodLimitsRenderTest, TableHoldsEveryLobeSurfaceBsdfChooses) {
    const float levels[] = {0.0f, 1e-4f, 0.5f, 1.0f};
    Rng rng(7, 0, 0);
    int chosen = 0, skipped = 0;
    for (int i = 0; i < 500; ++i) {
        auto pick = [&] { return levels[std::min(3, int(rng.next() * 4))]; };
        const Material m = testing::random_material(rng, pick);
        const AlbedoTables tables = AlbedoTables::compute(m);
        for (int j = 0; j < 16; ++j) {
            const float cos_o = std::max(1e-3f, rng.next());
            const Vec3 wo{std::sqrt(1 - cos_o * cos_o), 0, cos_o};
            const SurfaceBsdf bsdf(m, tables, m.base_color, wo, rng.next() < 0.5f);
            for (int k = 0; k < kLobeCount; ++k) {
                const bool can = lobe_can_scatter(LobeKind(k), m);
                if (bsdf.lobe_probability(LobeKind(k)) > 0) {
                    ASSERT_TRUE(can) << "lobe " << k << " of material " << i;
                    ++chosen;
                } else if (!can) {
                    ++skipped;
                }
            }
        }
    }
    EXPECT_GT(chosen, 5000);
    EXPECT_GT(skipped, 5000);  // the table is much smaller than every lobe of every mesh
}

TEST(MethodLimitsRenderTest, TableHoldsOnlyWhatTheRoomCanProduce) {
    const Scene scene = testing::make_room();
    const EventTable events(scene);
    int coats = 0, objects = 0;
    for (const Vertex& v : events.kinds().kinds()) {
        coats += v.lobe == Lobe::Coat ? 1 : 0;
        objects += v.event == EventType::Object ? 1 : 0;
    }
    EXPECT_EQ(coats, 1);    // the coated box only
    EXPECT_EQ(objects, 1);  // the emissive box only
}

}  // namespace
}  // namespace lpe::render
