// The same pixels for any thread count, sample split or crop; render-time AOVs that partition
// the beauty sum to it; the three integrators agree on the paths each can sample.
#include "test_scenes.h"

#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cstring>

namespace lpe::render {
namespace {

std::vector<AovRequest> requests(const std::vector<std::pair<std::string, std::string>>& list) {
    std::vector<AovRequest> out;
    for (const auto& [name, expression] : list) {
        out.push_back({name, CompiledExpression::compile(expression).value()});
    }
    return out;
}

using testing::render_room;

RenderSettings small() {
    return testing::small_room_settings();
}

bool same_bits(const std::vector<Rgb>& a, const std::vector<Rgb>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Rgb)) == 0;
}

TEST(DeterminismTest, SamePixelsForAnyThreadCount) {
    RenderSettings one = small(), two = small();
    one.threads = 1;
    two.threads = 2;
    const auto aovs = requests({{"gi", "C<RD>(.+L|.*[OB])"}});
    const RenderedFrame a = render_room(one, aovs), b = render_room(two, aovs);
    EXPECT_TRUE(same_bits(a.beauty, b.beauty));
    EXPECT_TRUE(same_bits(a.aovs[0], b.aovs[0]));
}

TEST(DeterminismTest, SampleRangesAddUp) {
    RenderSettings all = small(), first = small(), second = small();
    all.sample_end = 16;
    first.sample_end = 8;
    second.sample_begin = 8;
    second.sample_end = 16;
    const RenderedFrame f = render_room(all), a = render_room(first), b = render_room(second);
    for (std::size_t p = 0; p < f.beauty.size(); ++p) {
        const Rgb sum = a.beauty[p] + b.beauty[p];
        EXPECT_NEAR(sum.r, f.beauty[p].r, 1e-5f * std::max(1.0f, f.beauty[p].r)) << p;
        EXPECT_NEAR(sum.g, f.beauty[p].g, 1e-5f * std::max(1.0f, f.beauty[p].g)) << p;
    }
}

TEST(DeterminismTest, CropsTileTheFrame) {
    const RenderSettings whole = small();
    const RenderedFrame full = render_room(whole);
    std::vector<Rgb> tiled(full.beauty.size());
    for (const Crop& c :
         {Crop{0, 0, 16, 12}, Crop{16, 0, 32, 12}, Crop{0, 12, 16, 24}, Crop{16, 12, 32, 24}}) {
        RenderSettings s = small();
        s.crop = c;
        const RenderedFrame part = render_room(s);
        for (int y = c.y0; y < c.y1; ++y) {
            for (int x = c.x0; x < c.x1; ++x) {
                tiled[std::size_t(y * 32 + x)] = part.beauty[std::size_t(y * 32 + x)];
            }
        }
    }
    EXPECT_TRUE(same_bits(tiled, full.beauty));
}

TEST(DeterminismTest, PartitioningAovsSumToTheBeauty) {
    // The set of examples/beauty_partition/aovs.txt.
    const auto aovs = requests({{"emission", "C[LOB]"},
                                {"lighting", "C<RD>L"},
                                {"gi", "C<RD>(.+L|.*[OB])"},
                                {"specular", "C<R[GS]>L"},
                                {"reflection", "C<R[GS]>(.+L|.*[OB])"},
                                {"refraction", "C<T[GS]>.+"},
                                {"sss", "C<TD>.+"}});
    const RenderedFrame f = render_room(small(), aovs);
    double worst = 0;
    for (std::size_t p = 0; p < f.beauty.size(); ++p) {
        Rgb sum;
        for (const std::vector<Rgb>& aov : f.aovs) {
            sum += aov[p];
        }
        const Rgb d = sum - f.beauty[p];
        const double scale = std::max(1.0f, f.beauty[p].max_component());
        worst = std::max(worst,
                         double(std::max({std::abs(d.r), std::abs(d.g), std::abs(d.b)})) / scale);
    }
    EXPECT_LT(worst, 1e-5);
}

// Batch means over disjoint sample ranges give an honest standard error for the image mean.
struct BatchMean {
    double mean = 0, standard_error = 0;
};

BatchMean batch_mean(IntegratorKind integrator, const char* expression) {
    constexpr int kBatches = 8;
    const auto aovs = requests({{"aov", expression}});
    std::vector<double> means;
    for (int b = 0; b < kBatches; ++b) {
        RenderSettings s = small();
        s.width = 16;
        s.height = 12;
        s.integrator = integrator;
        // Batches by seed, not by sample range: ranges of one scrambled Sobol sequence are
        // correlated, so their spread would not be the error of their mean.
        s.seed = 1000 + std::uint64_t(b);
        s.sample_begin = 0;
        s.sample_end = 16;
        const RenderedFrame f = render_room(s, aovs);
        means.push_back(testing::image_mean(f, 0).mean);
    }
    BatchMean m;
    for (double v : means) {
        m.mean += v / kBatches;
    }
    double var = 0;
    for (double v : means) {
        var += (v - m.mean) * (v - m.mean) / (kBatches - 1);
    }
    m.standard_error = std::sqrt(var / kBatches);
    return m;
}

TEST(DeterminismTest, IntegratorsAgreeWhereEachCanSample) {
    // Diffuse lighting and GI from the area light: every integrator can sample these paths.
    for (const char* expression : {"C<RD>L'key'", "C<RD><RD>L'key'", "C<RD>.*B"}) {
        const BatchMean mis = batch_mean(IntegratorKind::Mis, expression);
        const BatchMean bsdf = batch_mean(IntegratorKind::Bsdf, expression);
        const BatchMean light = batch_mean(IntegratorKind::Light, expression);
        EXPECT_GT(mis.mean, 0) << expression;
        for (const auto& [name, other] : {std::pair{"bsdf", bsdf}, std::pair{"light", light}}) {
            const double bound = 4 * std::hypot(mis.standard_error, other.standard_error);
            EXPECT_NEAR(mis.mean, other.mean, bound) << expression << ": mis vs " << name;
        }
    }
}

TEST(DeterminismTest, EachIntegratorFailsWhereItMust) {
    // bsdf cannot hit a point light; light cannot find an emissive object after a bounce.
    EXPECT_EQ(batch_mean(IntegratorKind::Bsdf, "C.*L'fill'").mean, 0.0);
    EXPECT_GT(batch_mean(IntegratorKind::Mis, "C.*L'fill'").mean, 0.0);
    EXPECT_EQ(batch_mean(IntegratorKind::Light, "C.+O").mean, 0.0);
    EXPECT_GT(batch_mean(IntegratorKind::Mis, "C.+O").mean, 0.0);
}

}  // namespace
}  // namespace lpe::render
