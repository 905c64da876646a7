// Renders with known answers: a closed sphere of uniform emission, white furnaces for each
// material, bounded by standard errors estimated from the render itself (4 sigma: a false
// alarm about once in 16 000 checks).
#include "render/integrator.h"

#include "test_scenes.h"

#include "render/renderer.h"

#include <gtest/gtest.h>

namespace lpe::render {
namespace {

using testing::image_mean;

constexpr double kSigmas = 4.0;

std::vector<AovRequest> aovs(const std::vector<std::pair<std::string, std::string>>& list) {
    std::vector<AovRequest> out;
    for (const auto& [name, expression] : list) {
        Expected<CompiledExpression> c = CompiledExpression::compile(expression);
        EXPECT_TRUE(c.has_value()) << expression;
        out.push_back({name, std::move(c).value()});
    }
    return out;
}

RenderedFrame render_or_die(const Scene& scene,
                            const RenderSettings& settings,
                            const std::vector<AovRequest>& a) {
    Expected<RenderedFrame> frame = render(scene, settings, a, {});
    EXPECT_TRUE(frame.has_value());
    return std::move(frame).value();
}

void expect_near_mean(const RenderedFrame& frame,
                      int aov,
                      double expected,
                      const std::string& what) {
    const testing::ImageMean m = image_mean(frame, aov);
    const double bound = std::max(kSigmas * m.standard_error, 1e-5 * std::max(1.0, expected));
    EXPECT_NEAR(m.mean, expected, bound) << what << " (standard error " << m.standard_error << ")";
}

// Inside a closed surface of uniform emission E and albedo a, radiance is E / (1 - a) everywhere,
// split by bounce: CO = E, C<RD>O = aE, C<RD>{k}O = a^k E.
TEST(IntegratorTest, ClosedSphereOfUniformEmission) {
    const Scene scene = testing::make_emissive_sphere();

    for (IntegratorKind integrator : {IntegratorKind::Mis, IntegratorKind::Bsdf}) {
        RenderSettings s;
        s.width = s.height = 24;
        s.sample_end = 64;
        s.max_depth = 6;
        s.integrator = integrator;
        const RenderedFrame f = render_or_die(scene, s,
                                              aovs({{"direct", "CO"},
                                                    {"one", "C<RD>O"},
                                                    {"two", "C<RD><RD>O"},
                                                    {"gi", "C<RD>.*O"},
                                                    {"lights", "C.*L"}}));
        const std::string name = integrator_name(integrator);
        expect_near_mean(f, 0, 1.0, name + ": CO = E");
        expect_near_mean(f, 1, 0.5, name + ": C<RD>O = aE");
        expect_near_mean(f, 2, 0.25, name + ": C<RD><RD>O = a^2 E");
        // With at most 6 scattering vertices: sum of a^k for k = 1..6.
        expect_near_mean(f, 3, 1.0 - std::pow(0.5, 6), name + ": C<RD>.*O");
        expect_near_mean(f, -1, 2.0 - std::pow(0.5, 6), name + ": beauty");
        expect_near_mean(f, 4, 0.0, name + ": no lights");
        EXPECT_EQ(f.invalid, 0u);
    }
}

Scene furnace(const Material& material) {
    Scene scene;
    scene.materials.push_back(material);
    scene.meshes.push_back(testing::make_sphere({0, 0, 0}, 1, 32, 64, false, 0));
    scene.environment.color = Rgb(1.0f);
    scene.camera = testing::look_at({0, 0, 2.6f}, {0, 0, 0}, 0.5f);  // the sphere fills the frame
    return scene;
}

RenderSettings furnace_settings() {
    RenderSettings s;
    s.width = s.height = 24;
    s.sample_end = 64;
    s.max_depth = 64;
    return s;
}

// A white furnace returns the environment exactly for lossless materials.
TEST(IntegratorTest, WhiteFurnaceLosslessMaterials) {
    Material lambert = testing::diffuse(1.0f);
    Material metal;
    metal.base_color = Rgb(1.0f);
    metal.metallic = 1;
    metal.roughness = 0;
    Material glass;
    glass.base_color = Rgb(1.0f);
    glass.transmission = 1;
    glass.roughness = 0;
    glass.thin_walled = false;
    Material thin_glass = glass;
    thin_glass.thin_walled = true;
    for (const auto& [name, material] :
         std::vector<std::pair<std::string, Material>>{{"lambert", lambert},
                                                       {"smooth metal", metal},
                                                       {"smooth glass", glass},
                                                       {"thin glass", thin_glass}}) {
        for (float ior : {1.0001f, 1.5f, 2.4f}) {
            Material m = material;
            m.ior = ior;
            const RenderedFrame f = render_or_die(furnace(m), furnace_settings(), {});
            expect_near_mean(f, -1, 1.0, name + " ior " + std::to_string(ior));
            EXPECT_EQ(f.invalid, 0u) << name;
            if (name == "lambert" || name == "smooth metal") {
                break;  // the index of refraction does not matter
            }
        }
    }
}

// Rough, coated and sheen materials may lose energy (single scattering) but never gain it.
TEST(IntegratorTest, WhiteFurnaceNeverGainsEnergy) {
    for (float roughness : {0.0f, 1e-4f, 0.01f, 0.5f, 1.0f}) {
        Material rough_metal;
        rough_metal.base_color = Rgb(1.0f);
        rough_metal.metallic = 1;
        rough_metal.roughness = roughness;
        Material rough_glass;
        rough_glass.base_color = Rgb(1.0f);
        rough_glass.transmission = 1;
        rough_glass.roughness = roughness;
        rough_glass.thin_walled = false;
        Material plastic;  // dielectric specular over white diffuse
        plastic.base_color = Rgb(1.0f);
        plastic.metallic = 0;
        plastic.roughness = roughness;
        Material coated = testing::diffuse(1.0f);
        coated.clearcoat = 1;
        coated.clearcoat_roughness = roughness;
        Material sheen = testing::diffuse(1.0f);
        sheen.sheen_color = Rgb(1.0f);
        sheen.sheen_roughness = std::max(roughness, 0.0f);
        for (const auto& [name, material] :
             std::vector<std::pair<std::string, Material>>{{"metal", rough_metal},
                                                           {"glass", rough_glass},
                                                           {"plastic", plastic},
                                                           {"coat", coated},
                                                           {"sheen", sheen}}) {
            const RenderedFrame f = render_or_die(furnace(material), furnace_settings(), {});
            const testing::ImageMean m = image_mean(f, -1);
            const std::string what = name + " roughness " + std::to_string(roughness);
            EXPECT_LE(m.mean, 1.0 + kSigmas * m.standard_error + 1e-5) << what << " gains energy";
            // Single-scattering GGX at alpha = 1 loses up to ~70 % at normal incidence.
            EXPECT_GT(m.mean, 0.2) << what << " loses implausibly much";
            EXPECT_EQ(f.invalid, 0u) << what;
            ::testing::Test::RecordProperty(what, std::to_string(1.0 - m.mean));
        }
    }
}

std::shared_ptr<Texture> sky(int width, int height, bool uniform) {
    auto image = std::make_shared<Texture>();
    image->width = width;
    image->height = height;
    image->channels = 3;
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            // A bright band near the horizon on one side, a dim rest: importance sampling matters.
            const bool sun = !uniform && y > height / 3 && y < height / 2 && x < width / 8;
            const float v = uniform ? 1.0f : (sun ? 40.0f : 0.2f);
            image->texels.insert(image->texels.end(), {v, v, v});
        }
    }
    return image;
}

// An image environment of constant value 1 is a white furnace too: the importance-sampled
// image path (its 2-D distribution and solid-angle density) must return exactly the environment.
TEST(IntegratorTest, ImageEnvironmentFurnace) {
    Scene scene = furnace(testing::diffuse(1.0f));
    scene.environment.color = Rgb(0.0f);
    scene.environment.image = sky(64, 32, true);
    const RenderedFrame f = render_or_die(scene, furnace_settings(), {});
    expect_near_mean(f, -1, 1.0, "image furnace");
}

// With a non-uniform sky, light sampling (importance-sampled image) and BSDF sampling must agree.
// The batches are sample ranges of one render, which are independent estimates only with
// independent random numbers: batches of one scrambled Sobol sequence are correlated, so their
// spread is not the error of their mean. (With Sobol points, BSDF sampling of this smooth sky
// gains so much that the two estimators' errors come out about equal; that is the sampler's
// merit, not the light sampler's fault.)
TEST(IntegratorTest, ImageEnvironmentIntegratorsAgree) {
    Scene scene = furnace(testing::diffuse(0.8f));
    scene.environment.color = Rgb(0.0f);
    scene.environment.image = sky(64, 32, false);
    auto batch_mean = [&](IntegratorKind integrator) {
        std::vector<double> means;
        for (int b = 0; b < 8; ++b) {
            RenderSettings s = furnace_settings();
            s.width = s.height = 12;
            s.integrator = integrator;
            s.sampler = SamplerKind::Independent;
            s.sample_begin = b * 32;
            s.sample_end = (b + 1) * 32;
            means.push_back(image_mean(render_or_die(scene, s, {}), -1).mean);
        }
        double mean = 0, var = 0;
        for (double v : means) {
            mean += v / 8;
        }
        for (double v : means) {
            var += (v - mean) * (v - mean) / 7;
        }
        return std::pair{mean, std::sqrt(var / 8)};
    };
    const auto [mis, mis_se] = batch_mean(IntegratorKind::Mis);
    const auto [bsdf, bsdf_se] = batch_mean(IntegratorKind::Bsdf);
    const auto [light, light_se] = batch_mean(IntegratorKind::Light);
    EXPECT_NEAR(mis, bsdf, kSigmas * std::hypot(mis_se, bsdf_se));
    EXPECT_NEAR(mis, light, kSigmas * std::hypot(mis_se, light_se));
    // Importance sampling the sun should beat blind BSDF sampling by a wide margin.
    EXPECT_LT(light_se, bsdf_se);
}

}  // namespace
}  // namespace lpe::render
