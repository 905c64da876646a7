// Warps from the unit square to directions and discrete choices, each with its density.
#pragma once

#include "render/math.h"

#include <vector>

namespace lpe::render {

/// Cosine-weighted direction in the local hemisphere z > 0; pdf = cos / pi.
inline Vec3 sample_cosine_hemisphere(float u1, float u2) {
    // Concentric mapping of the square to the disk (Shirley and Chiu), then project up.
    const float a = 2 * u1 - 1, b = 2 * u2 - 1;
    float r = 0, phi = 0;
    if (a != 0 || b != 0) {
        if (a * a > b * b) {
            r = a;
            phi = (kPi / 4) * (b / a);
        } else {
            r = b;
            phi = (kPi / 2) - (kPi / 4) * (a / b);
        }
    }
    const float x = r * std::cos(phi), y = r * std::sin(phi);
    return {x, y, std::sqrt(std::max(0.0f, 1 - x * x - y * y))};
}

/// Uniform direction on the unit sphere; pdf = 1 / (4 pi).
inline Vec3 sample_uniform_sphere(float u1, float u2) {
    const float z = 1 - 2 * u1;
    const float r = std::sqrt(std::max(0.0f, 1 - z * z));
    const float phi = 2 * kPi * u2;
    return {r * std::cos(phi), r * std::sin(phi), z};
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
