// Tests of the warps: the cosine warp's polynomial sine and cosine against the library's.
#include "render/sampling.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lpe::render {
namespace {

TEST(SamplingTest, QuarterRangeSineAndCosineAreWithinFloatRounding) {
    // The polynomials replace std::sin and std::cos on |t| <= pi/4; within 2 float ulps of 1
    // (the warp's directions then move by no more than the library's own rounding would).
    for (int i = -1000; i <= 1000; ++i) {
        const float t = float(i) / 1000 * (kPi / 4);
        float s = 0, c = 0;
        sin_cos_quarter(t, s, c);
        EXPECT_NEAR(s, std::sin(double(t)), 1.2e-7) << t;
        EXPECT_NEAR(c, std::cos(double(t)), 1.2e-7) << t;
    }
}

TEST(SamplingTest, FullTurnSineAndCosineMatchTheLibrary) {
    // Every quarter's boundaries (u = k/8 is where the nearest quarter turn changes) and 1.
    for (int i = 0; i <= 4096; ++i) {
        const float u = float(i) / 4096;
        float s = 0, c = 0;
        sin_cos_turn(u, s, c);
        const double phi = 2 * M_PI * double(u);
        EXPECT_NEAR(s, std::sin(phi), 2.5e-7) << u;
        EXPECT_NEAR(c, std::cos(phi), 2.5e-7) << u;
    }
}

TEST(SamplingTest, CosineWarpIsTheConcentricMapProjectedUp) {
    // The exact concentric map in double precision; every corner, edge and diagonal of the
    // square included (a = 0, b = 0, |a| = |b|).
    constexpr int kSteps = 64;
    for (int i = 0; i <= kSteps; ++i) {
        for (int j = 0; j <= kSteps; ++j) {
            const float u1 = std::min(float(i) / kSteps, 0.99999994f);
            const float u2 = std::min(float(j) / kSteps, 0.99999994f);
            const double a = 2.0 * u1 - 1, b = 2.0 * u2 - 1;
            double x = 0, y = 0;
            if (a * a > b * b) {
                const double phi = M_PI / 4 * (b / a);
                x = a * std::cos(phi), y = a * std::sin(phi);
            } else if (b != 0) {
                const double phi = M_PI / 2 - M_PI / 4 * (a / b);
                x = b * std::cos(phi), y = b * std::sin(phi);
            }
            const Vec3 w = sample_cosine_hemisphere(u1, u2);
            EXPECT_NEAR(w.x, x, 3e-7) << u1 << " " << u2;
            EXPECT_NEAR(w.y, y, 3e-7) << u1 << " " << u2;
            EXPECT_GE(w.z, 0.0f);
            EXPECT_NEAR(double(w.x) * w.x + double(w.y) * w.y + double(w.z) * w.z, 1.0, 1e-6);
        }
    }
}

}  // namespace
}  // namespace lpe::render
