// Warps from the unit square to directions and discrete choices, each with its density.
#pragma once

#include "render/math.h"

#include <vector>

namespace lpe::render {

/// sin and cos of t for |t| <= pi/4, by their Taylor polynomials to degree 9 and 10. The
/// truncation errors, under 2e-9 and 2e-10, are below float rounding (6e-8 at 1). Without the
/// call and the range reduction of sincosf, this takes 40 % fewer instructions (callgrind of
/// examples/cornell).
inline void sin_cos_quarter(float t, float& sin_t, float& cos_t) {
    const float t2 = t * t;
    sin_t =
        t * (1 + t2 * (-1.0f / 6 + t2 * (1.0f / 120 + t2 * (-1.0f / 5040 + t2 * (1.0f / 362880)))));
    cos_t = 1
            + t2
                  * (-1.0f / 2
                     + t2
                           * (1.0f / 24
                              + t2 * (-1.0f / 720 + t2 * (1.0f / 40320 + t2 * (-1.0f / 3628800)))));
}

/// sin and cos of 2 pi u for u in [0, 1], from the quarter-range polynomials: u is split into
/// the nearest quarter turn k (exactly: 4u - k is exact in float) and an angle within pi/4 of
/// it, whose sine and cosine are swapped and negated by k. About half of sincosf's
/// instructions, and no call.
inline void sin_cos_turn(float u, float& sin_phi, float& cos_phi) {
    const float quarters = 4 * u;
    const int k = int(quarters + 0.5f);
    float s = 0, c = 0;
    sin_cos_quarter((quarters - float(k)) * (kPi / 2), s, c);
    switch (k & 3) {
        case 0:
            sin_phi = s, cos_phi = c;
            break;
        case 1:
            sin_phi = c, cos_phi = -s;
            break;
        case 2:
            sin_phi = -s, cos_phi = -c;
            break;
        default:
            sin_phi = -c, cos_phi = s;
            break;
    }
}

/// Cosine-weighted direction in the local hemisphere z > 0; pdf = cos / pi.
inline Vec3 sample_cosine_hemisphere(float u1, float u2) {
    // Concentric mapping of the square to the disk (Shirley and Chiu), then project up. The
    // angle is pi/4 * b/a, or pi/2 - pi/4 * a/b: cos and sin of a quarter-range angle t, the
    // second case with the two swapped (cos(pi/2 - t) = sin t).
    const float a = 2 * u1 - 1, b = 2 * u2 - 1;
    float x = 0, y = 0;
    if (a * a > b * b) {
        float sin_t = 0, cos_t = 0;
        sin_cos_quarter((kPi / 4) * (b / a), sin_t, cos_t);
        x = a * cos_t, y = a * sin_t;
    } else if (b != 0) {
        float sin_t = 0, cos_t = 0;
        sin_cos_quarter((kPi / 4) * (a / b), sin_t, cos_t);
        x = b * sin_t, y = b * cos_t;
    }
    return {x, y, std::sqrt(std::max(0.0f, 1 - x * x - y * y))};
}

/// Uniform direction on the unit sphere; pdf = 1 / (4 pi).
inline Vec3 sample_uniform_sphere(float u1, float u2) {
    const float z = 1 - 2 * u1;
    const float r = std::sqrt(std::max(0.0f, 1 - z * z));
    float sin_phi = 0, cos_phi = 0;
    sin_cos_turn(u2, sin_phi, cos_phi);
    return {r * cos_phi, r * sin_phi, z};
}

/// Uniform point in a triangle, as barycentrics (b1, b2) of the second and third vertex.
inline void sample_triangle(float u1, float u2, float& b1, float& b2) {
    // Heitz's low-distortion mapping would do too; the square-root warp is exact and simple.
    const float su = std::sqrt(u1);
    b1 = 1 - su;
    b2 = u2 * su;
}

/// A piecewise-constant distribution over n bins, sampled by inversion.
class Distribution1D {
public:
    Distribution1D() = default;
    explicit Distribution1D(std::vector<float> weights);

    std::size_t size() const { return m_pdf.size(); }
    float total() const { return m_total; }
    /// The bin holding u in [0, 1), and the probability of that bin.
    std::size_t sample(float u, float& probability) const;
    /// The continuous position in [0, 1) and its density.
    float sample_continuous(float u, float& density, std::size_t& bin) const;
    float probability(std::size_t bin) const { return m_pdf[bin]; }

private:
    std::vector<float> m_pdf;  ///< probability of each bin, summing to 1
    std::vector<float> m_cdf;  ///< size n + 1
    float m_total = 0;
};

/// A piecewise-constant distribution over a width x height grid (rows, then columns).
class Distribution2D {
public:
    Distribution2D() = default;
    Distribution2D(const std::vector<float>& weights, int width, int height);

    /// (u, v) in [0, 1)^2 with its density over the unit square.
    void sample(float u1, float u2, float& u, float& v, float& density) const;
    float density(float u, float v) const;
    bool empty() const { return m_rows.empty(); }

private:
    int m_width = 0, m_height = 0;
    Distribution1D m_marginal;
    std::vector<Distribution1D> m_rows;
};

}  // namespace lpe::render
