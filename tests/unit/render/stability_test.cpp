// Stability sweeps: materials from rough to perfectly smooth and from dense to index-matched
// glass, grazing view angles, lights from tiny to huge and from dim to very bright. Whatever the
// parameters, no NaN or infinite value may reach an output (the frame's sums, the variance
// report, the EXR in float and in half), and no render may return more energy than it was given:
// a white furnace at most its environment, a floor under a light at most its analytic radiance.
//
// Tolerances are statistical: the standard error of an image's mean is estimated from the
// per-pixel variances of the render itself (sqrt(sum of pixel variances) / pixels), and each
// sweep's bound is z standard errors with z Bonferroni-corrected for the number of checks in the
// sweep, at a family-wise false-alarm rate of 1e-4. Each check also allows 1e-5 relative for
// float summation. Every estimate's mean and standard error is recorded as a test property.
#include "test_scenes.h"

#include "render/bsdf.h"
#include "render/exr_output.h"
#include "render/renderer.h"
#include "render/rng.h"
#include "render/variance_report.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

namespace lpe::render {
namespace {

constexpr double kFamilyAlpha = 1e-4;

// z such that a standard normal exceeds it with probability alpha / checks (one-sided).
double bonferroni_z(int checks) {
    const double target = kFamilyAlpha / double(checks);
    double lo = 0, hi = 40;
    for (int i = 0; i < 200; ++i) {
        const double mid = (lo + hi) / 2;
        (0.5 * std::erfc(mid / std::sqrt(2.0)) > target ? lo : hi) = mid;
    }
    return hi;
}

// What a render's outputs hold, as far as the sweeps check.
struct Measured {
    double mean = 0;            ///< over the window, average of R, G and B
    double standard_error = 0;  ///< of `mean`, from the per-pixel variances
    std::uint64_t invalid = 0;  ///< contributions the integrator dropped as NaN or infinite
    std::string not_finite;     ///< the first output holding NaN or infinity ("" when none)
    double samples = 0;         ///< camera samples behind `mean` (pixels times spp)
};

bool finite(Rgb c) {
    return c.is_finite();
}
bool finite(float f) {
    return std::isfinite(f);
}
bool finite(Vec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

template <typename T>
std::string first_not_finite(const std::vector<T>& values, const std::string& name) {
    for (std::size_t i = 0; i < values.size(); ++i) {
        if (!finite(values[i])) {
            return name + " at pixel " + std::to_string(i);
        }
    }
    return "";
}

// Writes the frame as lpe-render does (every layer, variance, data) and reads every channel back.
std::string exr_not_finite(const RenderedFrame& frame, bool half) {
    const std::filesystem::path path =
        std::filesystem::temp_directory_path()
        / ("lpe_stability_" + std::to_string(getpid()) + (half ? "_half.exr" : ".exr"));
    ExrOptions options;
    options.half = half;
    options.variance = true;
    options.data = true;
    if (!write_exr(frame, path.string(), options).empty()) {
        return "the EXR could not be written";
    }
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) {
        return "the EXR could not be read";
    }
    const OIIO::ImageSpec& spec = in->spec();
    std::vector<float> pixels(std::size_t(spec.width) * std::size_t(spec.height)
                              * std::size_t(spec.nchannels));
    const bool read = in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data());
    in->close();
    std::filesystem::remove(path);
    if (!read) {
        return "the EXR could not be read";
    }
    for (std::size_t i = 0; i < pixels.size(); ++i) {
        if (!std::isfinite(pixels[i])) {
            return std::string(half ? "half" : "float") + " EXR channel "
                   + spec.channelnames[i % std::size_t(spec.nchannels)];
        }
    }
    return "";
}

Measured measure(const Scene& scene,
                 const RenderSettings& settings,
                 const std::vector<AovRequest>& aovs = {}) {
    Expected<RenderedFrame> rendered = render(scene, settings, aovs, {});
    EXPECT_TRUE(rendered.has_value());
    if (!rendered) {
        return {};
    }
    const RenderedFrame& f = *rendered;
    Measured m;
    m.invalid = f.invalid;
    const VarianceReport report = variance_report(f);
    const LayerVariance& beauty = report.beauty_and_aovs.front();
    m.mean = beauty.mean;
    const double pixels = double(f.width) * double(f.height);
    m.standard_error = std::sqrt(beauty.variance) / pixels;
    m.samples = pixels * f.samples;
    for (const std::string& bad :
         {first_not_finite(f.beauty, "beauty"), first_not_finite(f.beauty_squares, "squares"),
          first_not_finite(f.alpha, "alpha"), first_not_finite(f.depth, "depth"),
          first_not_finite(f.normal, "normal"), first_not_finite(f.albedo, "albedo")}) {
        if (m.not_finite.empty()) {
            m.not_finite = bad;
        }
    }
    for (std::size_t a = 0; a < f.aovs.size() && m.not_finite.empty(); ++a) {
        m.not_finite = first_not_finite(f.aovs[a], f.aov_names[a]);
        if (m.not_finite.empty()) {
            m.not_finite = first_not_finite(f.aov_squares[a], f.aov_names[a] + " squares");
        }
    }
    for (const LayerVariance& layer : report.beauty_and_aovs) {
        if (m.not_finite.empty() && !(std::isfinite(layer.variance) && std::isfinite(layer.mean))) {
            m.not_finite = "the variance report of " + layer.name;
        }
    }
    for (bool half : {false, true}) {
        if (m.not_finite.empty()) {
            m.not_finite = exr_not_finite(f, half);
        }
    }
    return m;
}

// What the standard error estimated from the samples cannot see: an event of probability p
// that no sample happened to hit (rays missing a huge light, whose share is 8e-5 at size 100).
// With N samples and no hit, p < 3 / N at 95 % confidence (the "rule of three"), so the
// estimate may be off by up to 3 / N of its value without the samples showing any variance.
double unseen_event_slack(const Measured& m, double bound) {
    return m.samples > 0 ? 3.0 / m.samples * std::abs(bound) : 0.0;
}

// The checks every sweep makes, plus the energy bound: mean <= bound + z SE (+ float slack).
void expect_stable(const Measured& m, double bound, double z, const std::string& what) {
    EXPECT_EQ(m.not_finite, "") << what << ": NaN or infinity in an output";
    EXPECT_EQ(m.invalid, 0u) << what << ": NaN or infinite contributions";
    EXPECT_LE(m.mean,
              bound + z * m.standard_error + 1e-5 * std::abs(bound) + unseen_event_slack(m, bound))
        << what << " gains energy (standard error " << m.standard_error << ")";
    // The estimate and its standard error, in the test's log and its XML report.
    std::printf("  %-64s %.6g +- %.3g\n", what.c_str(), m.mean, m.standard_error);
    ::testing::Test::RecordProperty(
        what, std::to_string(m.mean) + " +- " + std::to_string(m.standard_error));
}

// Both sides: the estimate agrees with an analytic answer.
void expect_agrees(const Measured& m, double expected, double z, const std::string& what) {
    expect_stable(m, expected, z, what);
    EXPECT_GE(m.mean, expected - z * m.standard_error - 1e-5 * std::abs(expected)
                          - unseen_event_slack(m, expected))
        << what << " loses energy (standard error " << m.standard_error << ")";
}

RenderSettings small(IntegratorKind integrator = IntegratorKind::Mis) {
    RenderSettings s;
    s.width = s.height = 16;
    s.sample_end = 32;
    s.max_depth = 64;
    s.integrator = integrator;
    return s;
}

// A sphere of `material` in a white furnace (environment 1), silhouette in view. With smooth
// normals, the shading normal meets the view ray at grazing angles all along the silhouette.
Scene furnace(const Material& material, bool smooth_normals) {
    Scene scene;
    scene.materials.push_back(material);
    scene.meshes.push_back(testing::make_sphere({0, 0, 0}, 1, 24, 48, false, 0));
    if (smooth_normals) {
        for (const Vec3& p : scene.meshes[0].positions) {
            scene.meshes[0].normals.push_back(normalize(p));
        }
    }
    scene.environment.color = Rgb(1.0f);
    scene.camera = testing::look_at({0, 0, 3}, {0, 0, 0}, 0.8f);
    return scene;
}

Material metal(float roughness) {
    Material m;
    m.base_color = Rgb(1.0f);
    m.metallic = 1;
    m.roughness = roughness;
    return m;
}

Material glass(float roughness, float ior, bool thin) {
    Material m;
    m.base_color = Rgb(1.0f);
    m.transmission = 1;
    m.roughness = roughness;
    m.ior = ior;
    m.thin_walled = thin;
    return m;
}

Material plastic(float roughness, float ior) {
    Material m;
    m.base_color = Rgb(1.0f);
    m.roughness = roughness;
    m.ior = ior;
    return m;
}

const float kRoughness[] = {1.0f, 0.5f, 0.1f, 0.01f, 1e-3f, 1e-4f, 0.0f};
const float kIor[] = {2.4f, 1.8f, 1.5f, 1.33f, 1.1f, 1.01f, 1.001f, 1.0001f};

// Roughness from 1 to 0 against the index of refraction from 2.4 to 1.0001, for solid glass,
// thin glass and plastic; metal, coat and sheen against roughness alone. Flat and smooth
// shading. Nothing may return more than the furnace's 1.
TEST(StabilityTest, FurnaceSweepRoughnessAndIor) {
    std::vector<std::pair<std::string, Material>> materials;
    for (float r : kRoughness) {
        const std::string rs = " roughness " + std::to_string(r);
        for (float ior : kIor) {
            const std::string is = " ior " + std::to_string(ior);
            materials.emplace_back("solid glass" + rs + is, glass(r, ior, false));
            materials.emplace_back("thin glass" + rs + is, glass(r, ior, true));
            materials.emplace_back("plastic" + rs + is, plastic(r, ior));
        }
        materials.emplace_back("metal" + rs, metal(r));
        Material coat = testing::diffuse(1.0f);
        coat.clearcoat = 1;
        coat.clearcoat_roughness = r;
        materials.emplace_back("coat" + rs, coat);
        Material sheen = testing::diffuse(1.0f);
        sheen.sheen_color = Rgb(1.0f);
        sheen.sheen_roughness = r;
        materials.emplace_back("sheen" + rs, sheen);
    }
    const double z = bonferroni_z(int(materials.size()) * 2);
    for (const auto& [name, material] : materials) {
        for (bool smooth : {false, true}) {
            const Measured m = measure(furnace(material, smooth), small());
            expect_stable(m, 1.0, z, name + (smooth ? " smooth" : " flat"));
            EXPECT_GT(m.mean, 0.2) << name << " loses implausibly much";
        }
    }
}

// A large plane seen at elevations down to 0.01 degrees, in the furnace: the view ray meets the
// surface almost tangentially. Its radiance never exceeds the environment's.
TEST(StabilityTest, GrazingViewAngles) {
    const float elevations_deg[] = {30.0f, 5.0f, 2.0f, 1.0f, 0.1f, 0.01f};
    std::vector<std::pair<std::string, Material>> materials{
        {"lambert", testing::diffuse(1.0f)},    {"metal 0", metal(0)},
        {"metal 1e-4", metal(1e-4f)},           {"metal 0.3", metal(0.3f)},
        {"plastic 0", plastic(0, 1.5f)},        {"plastic 1e-3", plastic(1e-3f, 2.4f)},
        {"thin glass 0", glass(0, 1.5f, true)}, {"thin glass 0.2", glass(0.2f, 1.5f, true)}};
    materials.emplace_back("plastic 0.3", plastic(0.3f, 1.5f));
    for (float r : {0.0f, 1e-3f, 0.3f}) {
        Material coat = testing::diffuse(1.0f);
        coat.clearcoat = 1;
        coat.clearcoat_roughness = r;
        materials.emplace_back("coat " + std::to_string(r), coat);
    }
    Material sheen = testing::diffuse(1.0f);
    sheen.sheen_color = Rgb(1.0f);
    sheen.sheen_roughness = 0.3f;
    materials.emplace_back("sheen", sheen);
    const double z = bonferroni_z(int(materials.size() * std::size(elevations_deg)));
    for (const auto& [name, material] : materials) {
        for (float elevation : elevations_deg) {
            Scene scene;
            scene.materials.push_back(material);
            scene.meshes.push_back(
                testing::make_quad({-500, 0, 500}, {1000, 0, 0}, {0, 0, -1000}, 0));
            scene.environment.color = Rgb(1.0f);
            const float e = elevation * kPi / 180;
            scene.camera =
                testing::look_at({0, 10 * std::sin(e), 10 * std::cos(e)}, {0, 0, 0}, 0.01f);
            const Measured m = measure(scene, small());
            expect_stable(m, 1.0, z, name + " at " + std::to_string(elevation) + " degrees");
        }
    }
}

// The layered lobes one point at a time, at angles from normal incidence to 1e-5 from grazing:
// the expected sample weight (the surface's albedo) never exceeds 1. SurfaceBsdf's layering
// tables once stopped short of grazing and under-integrated the sheen lobe, and each of these
// returned up to 30 % more than it received near grazing.
TEST(StabilityTest, LayeredLobesNeverGainAtAnyAngle) {
    std::vector<std::pair<std::string, Material>> materials;
    for (float r : {0.0f, 1e-3f, 0.3f}) {
        materials.emplace_back("plastic " + std::to_string(r), plastic(r, 1.5f));
        Material coat = testing::diffuse(1.0f);
        coat.clearcoat = 1;
        coat.clearcoat_roughness = r;
        materials.emplace_back("coat " + std::to_string(r), coat);
    }
    for (float r : {0.0f, 0.1f, 0.3f, 1.0f}) {
        Material sheen = testing::diffuse(1.0f);
        sheen.sheen_color = Rgb(1.0f);
        sheen.sheen_roughness = r;
        materials.emplace_back("sheen " + std::to_string(r), sheen);
    }
    const float cosines[] = {1e-5f, 1e-3f, 0.01f, 0.02f, 0.035f, 0.05f, 0.1f, 0.3f, 1.0f};
    const double z = bonferroni_z(int(materials.size() * std::size(cosines)));
    constexpr int kSamples = 20000;
    for (const auto& [name, material] : materials) {
        const AlbedoTables tables = AlbedoTables::compute(material);
        for (float c : cosines) {
            const Vec3 wo{std::sqrt(1 - c * c), 0, c};
            const SurfaceBsdf bsdf(material, tables, material.base_color, wo, true);
            Rng rng(11, 0, 0);
            double sum = 0, sum2 = 0;
            for (int i = 0; i < kSamples; ++i) {
                LobeKind lobe = LobeKind::Diffuse;
                double w = 0;
                if (bsdf.choose_lobe(rng.next(), lobe)) {
                    const float u1 = rng.next(), u2 = rng.next();
                    const LobeSample s = bsdf.sample(lobe, u1, u2);
                    if (s.pdf > 0) {
                        w = double(s.weight.average() / bsdf.lobe_probability(lobe));
                    }
                }
                ASSERT_TRUE(std::isfinite(w)) << name << " at cos " << c;
                sum += w;
                sum2 += w * w;
            }
            const double mean = sum / kSamples;
            const double se = std::sqrt(std::max(0.0, sum2 / kSamples - mean * mean) / kSamples);
            EXPECT_LE(mean, 1 + z * se + 1e-5) << name << " at cos " << c << " returns " << mean;
        }
    }
}

// The camera halfway between a floor (albedo 0.5) and a light above it, looking straight down
// with a narrow view: it sees the floor right under the light.
constexpr float kFloorAlbedo = 0.5f;

Scene floor_scene(float height) {
    Scene scene;
    scene.materials.push_back(testing::diffuse(kFloorAlbedo));
    scene.meshes.push_back(testing::make_quad({-1, 0, -1}, {0, 0, 2}, {2, 0, 0}, 0));  // faces +y
    Camera& c = scene.camera;
    c.yfov = 1e-3f;
    // Right +x, up -z, back +y: looking down -y.
    const float rows[3][4] = {{1, 0, 0, 0}, {0, 0, 1, height / 2}, {0, -1, 0, 0}};
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 4; ++j) {
            c.world_from_camera.m[i][j] = rows[i][j];
        }
    }
    return scene;
}

// A square area light of half-size s, `height` above the floor, facing down, radiance le.
Scene area_light_scene(float s, float height, float le) {
    Scene scene = floor_scene(height);
    scene.materials.push_back(testing::emitter(Rgb(le), true));
    scene.meshes.push_back(testing::make_quad({-s, height, -s}, {2 * s, 0, 0}, {0, 0, 2 * s}, 1));
    return scene;
}

// The form factor from the point under the centre of a square of half-size s at height h:
// (4 / pi) X / sqrt(1 + X^2) atan(X / sqrt(1 + X^2)), X = s / h. The floor's radiance there is
// albedo * le * F.
double square_form_factor(double s, double h) {
    const double x = s / h, r = std::sqrt(1 + x * x);
    return 4 / kPi * x / r * std::atan(x / r);
}

// An area light nearer to the surface than one unit: NEE's shadow ray once ran past the light's
// own surface (its origin offset towards the light by more than the ray was shortened), and
// such a light lit nothing by light samples. The light integrator must agree with the
// analytic radiance at every height.
TEST(StabilityTest, AreaLightNearerThanOneUnit) {
    const float heights[] = {1e-2f, 0.3f, 1.0f, 3.0f};
    const double z = bonferroni_z(int(std::size(heights)) * 2 * 2);
    for (float h : heights) {
        for (IntegratorKind integrator : {IntegratorKind::Light, IntegratorKind::Mis}) {
            const float s = 0.5f * h;
            const double expected = kFloorAlbedo * square_form_factor(s, h);
            expect_agrees(
                measure(area_light_scene(s, h, 1), small(integrator)), expected, z,
                std::string(integrator_name(integrator)) + " light at height " + std::to_string(h));
        }
    }
}

// Light sizes from 1e-4 to 1e4 at height 1, with radiance 1 / F (so the tiny ones are very
// bright): the floor's radiance is 0.5 for each. Estimators that cannot be expected to find a
// light efficiently (BSDF rays for a tiny one, light samples over a huge one, whose variance the
// samples underestimate) are held to the upper bound only.
TEST(StabilityTest, TinyAndHugeAreaLights) {
    const float sizes[] = {1e-4f, 1e-2f, 1.0f, 1e2f, 1e4f};
    const double z = bonferroni_z(int(std::size(sizes)) * 3 * 2);
    for (float s : sizes) {
        const double f = square_form_factor(s, 1);
        const float le = float(1 / f);
        const double expected = kFloorAlbedo * double(le) * f;
        for (IntegratorKind integrator :
             {IntegratorKind::Mis, IntegratorKind::Light, IntegratorKind::Bsdf}) {
            const Measured m = measure(area_light_scene(s, 1, le), small(integrator));
            const std::string what =
                std::string(integrator_name(integrator)) + " light size " + std::to_string(s);
            const bool efficient = integrator == IntegratorKind::Mis
                                   || (integrator == IntegratorKind::Light && s <= 1)
                                   || (integrator == IntegratorKind::Bsdf && s >= 1);
            if (efficient) {
                expect_agrees(m, expected, z, what);
            } else {
                expect_stable(m, expected, z, what);
            }
        }
    }
}

// One light of half-size 0.1 from radiance 1 to 1e18: the floor's radiance scales exactly.
TEST(StabilityTest, VeryBrightAreaLights) {
    const float radiances[] = {1.0f, 1e4f, 1e8f, 1e12f, 1e16f, 1e18f};
    const double z = bonferroni_z(int(std::size(radiances)) * 2 * 2);
    const double f = square_form_factor(0.1, 1);
    for (float le : radiances) {
        for (IntegratorKind integrator : {IntegratorKind::Mis, IntegratorKind::Light}) {
            const Measured m = measure(area_light_scene(0.1f, 1, le), small(integrator));
            const double expected = kFloorAlbedo * double(le) * f;
            expect_agrees(
                m, expected, z,
                std::string(integrator_name(integrator)) + " radiance " + std::to_string(le));
        }
    }
}

// Emitters of radiance up to 1e18 filling the view, seen directly and in a mirror: the pixels
// hold exactly the emission (times the mirror's reflectance of 1).
TEST(StabilityTest, VeryBrightEmittersSeen) {
    for (float le : {1e4f, 1e8f, 1e12f, 1e16f, 1e18f}) {
        for (bool is_light : {true, false}) {
            for (bool mirror : {false, true}) {
                Scene scene;
                scene.materials.push_back(testing::emitter(Rgb(le), is_light));
                scene.materials.push_back(metal(0));
                if (mirror) {
                    // The camera looks down -z at a mirror; the emitter is behind the camera.
                    scene.meshes.push_back(
                        testing::make_quad({-30, -30, 1}, {0, 60, 0}, {60, 0, 0}, 0));
                    scene.meshes.push_back(
                        testing::make_quad({-20, -20, -2}, {40, 0, 0}, {0, 40, 0}, 1));
                } else {
                    scene.meshes.push_back(
                        testing::make_quad({-20, -20, -2}, {40, 0, 0}, {0, 40, 0}, 0));
                }
                scene.camera = testing::look_at({0, 0, 0}, {0, 0, -1}, 0.5f);
                const std::string what = std::string(is_light ? "light" : "object") + " "
                                         + std::to_string(le) + (mirror ? " in a mirror" : "");
                const Measured m = measure(scene, small());
                expect_agrees(m, double(le), 0, what);
            }
        }
    }
}

// Point lights from 1 mm to 1 km above the floor, and directional light down to 0.1 degrees
// above the horizon: analytic answers for mis and light (bsdf cannot find delta lights).
TEST(StabilityTest, PunctualLightsNearFarAndGrazing) {
    const float heights[] = {1e-3f, 1.0f, 1e3f};
    const float angles_deg[] = {0.0f, 60.0f, 89.0f, 89.9f};
    const double z = bonferroni_z(int(std::size(heights) + std::size(angles_deg)) * 2 * 2);
    for (IntegratorKind integrator : {IntegratorKind::Mis, IntegratorKind::Light}) {
        const std::string name = integrator_name(integrator);
        for (float h : heights) {
            Scene scene = floor_scene(h);
            PunctualLight point;
            point.position = {0, h, 0};
            point.intensity = Rgb(float(kPi) * h * h / kFloorAlbedo);  // radiance 1 below it
            scene.lights.push_back(point);
            expect_agrees(measure(scene, small(integrator)), 1.0, z,
                          name + " point light at " + std::to_string(h));
        }
        for (float angle : angles_deg) {
            Scene scene = floor_scene(1);
            PunctualLight sun;
            sun.type = LightType::Directional;
            const float a = angle * kPi / 180;
            sun.direction = {std::sin(a), -std::cos(a), 0};
            sun.intensity = Rgb(1e5f);
            scene.lights.push_back(sun);
            const double expected = kFloorAlbedo * 1e5 * std::cos(double(a)) / kPi;
            expect_agrees(measure(scene, small(integrator)), expected, z,
                          name + " sun at " + std::to_string(angle) + " degrees from zenith");
        }
    }
}

}  // namespace
}  // namespace lpe::render
