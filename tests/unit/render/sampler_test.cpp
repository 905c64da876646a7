// The sample patterns: the scrambled Sobol points are stratified as a (0, m, 2)-net in every 2D
// dimension and per 1D dimension, depend only on (seed, pixel, sample index), are uniform on
// average over pixels and uncorrelated between dimensions; the independent pattern is PCG32.
#include "render/sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace lpe::render {
namespace {

constexpr int kDimensions = 12;  // two bounces' worth: film, then 5 per bounce

// The first n samples of pixel `pixel`, dimension by dimension: the 2D dimensions (even
// slots) as points, the 1D ones (odd slots) as numbers.
struct Pattern {
    std::vector<std::vector<Sample2>> points;  // [dimension][sample]
    std::vector<std::vector<float>> numbers;   // [dimension][sample]
};

Pattern draw(SamplerKind kind, std::uint64_t seed, std::uint64_t pixel, int begin, int n) {
    Pattern p;
    p.points.resize(kDimensions / 2);
    p.numbers.resize(kDimensions / 2);
    for (int s = begin; s < begin + n; ++s) {
        Sampler sampler(kind, seed, pixel, std::uint64_t(s));
        for (int d = 0; d < kDimensions / 2; ++d) {
            p.points[std::size_t(d)].push_back(sampler.next_2d());
            p.numbers[std::size_t(d)].push_back(sampler.next_1d());
        }
    }
    return p;
}

// Every elementary interval of area 2^-m (2^a by 2^b cells, a + b = m) holds exactly one point.
bool is_net(const std::vector<Sample2>& points, int m) {
    for (int a = 0; a <= m; ++a) {
        const int b = m - a;
        std::vector<int> count(std::size_t(1) << m, 0);
        for (const Sample2& s : points) {
            const auto i = std::size_t(s.u * float(1 << a));
            const auto j = std::size_t(s.v * float(1 << b));
            ++count[(i << b) | j];
        }
        for (int c : count) {
            if (c != 1) {
                return false;
            }
        }
    }
    return true;
}

bool is_stratified(const std::vector<float>& numbers, int m) {
    std::vector<int> count(std::size_t(1) << m, 0);
    for (float x : numbers) {
        ++count[std::size_t(x * float(1 << m))];
    }
    for (int c : count) {
        if (c != 1) {
            return false;
        }
    }
    return true;
}

// The sampler's Sobol numbers, computed as the definition says: full 32-bit reversals
// throughout (the sampler computes only the 24 bits of each that reach a number).
struct ReferenceSobol {
    std::uint32_t index_reversed;
    std::uint64_t pixel_key;
    std::uint32_t dimension = 0;

    ReferenceSobol(std::uint64_t seed, std::uint64_t pixel, std::uint64_t sample)
        : index_reversed(sobol_detail::reverse_bits(std::uint32_t(sample))),
          pixel_key(mix64(seed ^ mix64(pixel * 0x9e3779b97f4a7c15ull + 0x632be59bd9b4e019ull))) {}

    std::uint32_t next_seed() {
        return sobol_detail::hash32(pixel_key + 0xd1b54a32d192ed03ull * ++dimension);
    }
    std::uint32_t index(std::uint32_t seed) const {
        using namespace sobol_detail;
        return reverse_bits(laine_karras(index_reversed, seed));
    }
    float next_1d() {
        using namespace sobol_detail;
        const std::uint32_t seed = next_seed();
        return to_unit(reverse_bits(laine_karras(index(seed), seed ^ 0xa511e9b3u)));
    }
    Sample2 next_2d() {
        using namespace sobol_detail;
        const std::uint32_t seed = next_seed();
        const std::uint32_t i = index(seed);
        return {
            to_unit(reverse_bits(laine_karras(i, seed ^ 0xa511e9b3u))),
            to_unit(reverse_bits(laine_karras(sobol_dimension_1_reversed(i), seed ^ 0x63d83595u)))};
    }
};

TEST(SamplerTest, SobolNumbersAreThoseOfFullReversals) {
    int compared = 0;
    for (std::uint64_t seed : {0ull, 7ull, 0xfedcba9876543210ull}) {
        for (std::uint64_t pixel : {0ull, 1ull, 65535ull, 123456789ull}) {
            // Sample indices past 2^24 too: their high bits reach the numbers through the
            // index's reversal.
            for (std::uint64_t sample : {0ull, 1ull, 2ull, 3ull, 255ull, 256ull, 65537ull,
                                         16777215ull, 16777216ull, 0x9abcdefull, 0xffffffffull}) {
                Sampler sampler(SamplerKind::Sobol, seed, pixel, sample);
                ReferenceSobol reference(seed, pixel, sample);
                for (int d = 0; d < 8; ++d) {
                    const Sample2 a = sampler.next_2d(), b = reference.next_2d();
                    EXPECT_EQ(a.u, b.u) << "sample " << sample << ", dimension " << d;
                    EXPECT_EQ(a.v, b.v) << "sample " << sample << ", dimension " << d;
                    EXPECT_EQ(sampler.next_1d(), reference.next_1d())
                        << "sample " << sample << ", dimension " << d;
                    ++compared;
                }
            }
        }
    }
    EXPECT_EQ(compared, 3 * 4 * 11 * 8);
}

TEST(SamplerTest, EveryDimensionIsStratifiedOverPowerOfTwoBlocks) {
    for (int m : {2, 4, 6, 8, 10}) {
        for (std::uint64_t pixel : {0ull, 1ull, 12345ull}) {
            // Any aligned block of 2^m samples, not only the first.
            for (int block : {0, 3}) {
                const int n = 1 << m;
                const Pattern p = draw(SamplerKind::Sobol, 7, pixel, block * n, n);
                for (int d = 0; d < kDimensions / 2; ++d) {
                    EXPECT_TRUE(is_net(p.points[std::size_t(d)], m))
                        << "2D dimension " << d << ", 2^" << m << " samples, pixel " << pixel
                        << ", block " << block;
                    EXPECT_TRUE(is_stratified(p.numbers[std::size_t(d)], m))
                        << "1D dimension " << d << ", 2^" << m << " samples, pixel " << pixel
                        << ", block " << block;
                }
            }
        }
    }
}

TEST(SamplerTest, IndependentNumbersAreNotANet) {
    // The check above can fail: 256 independent points are almost never a (0, 8, 2)-net.
    const Pattern p = draw(SamplerKind::Independent, 7, 0, 0, 256);
    EXPECT_FALSE(is_net(p.points[0], 8));
    EXPECT_FALSE(is_stratified(p.numbers[0], 8));
}

TEST(SamplerTest, NumbersAreInTheUnitIntervalAndDependOnlyOnSeedPixelAndSample) {
    for (SamplerKind kind : {SamplerKind::Sobol, SamplerKind::Independent}) {
        const Pattern a = draw(kind, 3, 99, 0, 64), b = draw(kind, 3, 99, 0, 64);
        const Pattern later = draw(kind, 3, 99, 32, 32);
        for (std::size_t d = 0; d < a.points.size(); ++d) {
            for (std::size_t s = 0; s < 64; ++s) {
                EXPECT_GE(a.points[d][s].u, 0.0f);
                EXPECT_LT(a.points[d][s].u, 1.0f);
                EXPECT_GE(a.points[d][s].v, 0.0f);
                EXPECT_LT(a.points[d][s].v, 1.0f);
                EXPECT_GE(a.numbers[d][s], 0.0f);
                EXPECT_LT(a.numbers[d][s], 1.0f);
                EXPECT_EQ(a.points[d][s].u, b.points[d][s].u);
                EXPECT_EQ(a.numbers[d][s], b.numbers[d][s]);
            }
            // Sample 32 is the same whether the range starts at 0 or at 32 (--samples splits).
            EXPECT_EQ(a.points[d][32].u, later.points[d][0].u);
            EXPECT_EQ(a.points[d][32].v, later.points[d][0].v);
            EXPECT_EQ(a.numbers[d][32], later.numbers[d][0]);
        }
        const Pattern other_pixel = draw(kind, 3, 100, 0, 1), other_seed = draw(kind, 4, 99, 0, 1);
        EXPECT_NE(a.points[0][0].u, other_pixel.points[0][0].u);
        EXPECT_NE(a.points[0][0].u, other_seed.points[0][0].u);
    }
}

TEST(SamplerTest, IndependentPatternIsPcg32) {
    Rng rng(5, 17, 3);
    Sampler sampler(SamplerKind::Independent, 5, 17, 3);
    const Sample2 p = sampler.next_2d();
    EXPECT_EQ(p.u, rng.next());
    EXPECT_EQ(p.v, rng.next());
    EXPECT_EQ(sampler.next_1d(), rng.next());
}

TEST(SamplerTest, ContinuingIndependentlyKeepsTheSobolDimensionsAndThenDrawsPcg32) {
    Sampler sobol(SamplerKind::Sobol, 5, 17, 3), switched(SamplerKind::Sobol, 5, 17, 3);
    for (int d = 0; d < 3; ++d) {
        const Sample2 a = sobol.next_2d(), b = switched.next_2d();
        EXPECT_EQ(a.u, b.u);
        EXPECT_EQ(a.v, b.v);
        EXPECT_EQ(sobol.next_1d(), switched.next_1d());
    }
    switched.continue_independent();
    Rng rng(5, 17, 3);
    const Sample2 p = switched.next_2d();
    EXPECT_EQ(p.u, rng.next());
    EXPECT_EQ(p.v, rng.next());
    EXPECT_EQ(switched.next_1d(), rng.next());
    EXPECT_NE(sobol.next_1d(), Rng(5, 17, 3).next());
}

// Over many pixels, sample 0 of each dimension is uniform (mean 1/2, variance 1/12), and two
// dimensions of the same sample are uncorrelated: the scrambles are independent per pixel and
// dimension. Bounds are 5 standard errors of the estimates over kPixels pixels.
TEST(SamplerTest, PixelsAreUniformAndDimensionsUncorrelated) {
    constexpr int kPixels = 20000;
    std::vector<double> sum(kDimensions, 0), sum_sq(kDimensions, 0);
    std::vector<double> cross(kDimensions - 1, 0);
    for (int pixel = 0; pixel < kPixels; ++pixel) {
        for (int sample : {0, 5}) {
            Sampler sampler(SamplerKind::Sobol, 11, std::uint64_t(pixel), std::uint64_t(sample));
            std::vector<double> x;
            for (int d = 0; d < kDimensions / 2; ++d) {
                const Sample2 p = sampler.next_2d();
                x.push_back(p.u);
                x.push_back(sampler.next_1d());
            }
            for (int d = 0; d < kDimensions; ++d) {
                sum[std::size_t(d)] += x[std::size_t(d)];
                sum_sq[std::size_t(d)] += x[std::size_t(d)] * x[std::size_t(d)];
                if (d + 1 < kDimensions) {
                    cross[std::size_t(d)] +=
                        (x[std::size_t(d)] - 0.5) * (x[std::size_t(d + 1)] - 0.5);
                }
            }
        }
    }
    const double n = 2.0 * kPixels;
    for (int d = 0; d < kDimensions; ++d) {
        const double mean = sum[std::size_t(d)] / n;
        EXPECT_NEAR(mean, 0.5, 5 * std::sqrt(1.0 / 12 / n)) << "dimension " << d;
        EXPECT_NEAR(sum_sq[std::size_t(d)] / n, 1.0 / 3, 5 * std::sqrt(4.0 / 45 / n))
            << "dimension " << d;
        if (d + 1 < kDimensions) {
            // Covariance of two independent uniforms: 0, standard error 1/12 / sqrt(n).
            EXPECT_NEAR(cross[std::size_t(d)] / n, 0.0, 5 * (1.0 / 12) / std::sqrt(n))
                << "dimensions " << d << " and " << d + 1;
        }
    }
}

}  // namespace
}  // namespace lpe::render
