// Piecewise-constant distributions for importance sampling (environment maps, area lights).
#include "render/sampling.h"

#include <algorithm>
#include <numeric>

namespace lpe::render {

Distribution1D::Distribution1D(std::vector<float> weights) : m_pdf(std::move(weights)) {
    for (float& w : m_pdf) {
        w = std::isfinite(w) ? std::max(w, 0.0f) : 0.0f;
    }
    // Sum in double so that large tables do not lose their small bins.
    double total = std::accumulate(m_pdf.begin(), m_pdf.end(), 0.0);
    m_total = float(total);
    if (total <= 0) {
        // Nothing to prefer: fall back to uniform.
        std::fill(m_pdf.begin(), m_pdf.end(), 1.0f);
        total = double(m_pdf.size());
    }
    m_cdf.assign(m_pdf.size() + 1, 0.0f);
    double running = 0;
    for (std::size_t i = 0; i < m_pdf.size(); ++i) {
        m_pdf[i] = float(m_pdf[i] / total);
        running += m_pdf[i];
        m_cdf[i + 1] = float(running);
    }
    m_cdf.back() = 1.0f;
}

std::size_t Distribution1D::sample(float u, float& probability) const {
    const auto it = std::upper_bound(m_cdf.begin() + 1, m_cdf.end(), u);
    std::size_t bin = std::size_t(it - m_cdf.begin()) - 1;
    bin = std::min(bin, m_pdf.size() - 1);
    // Skip empty bins that share a cdf value with their neighbour.
    while (m_pdf[bin] == 0 && bin + 1 < m_pdf.size()) {
        ++bin;
    }
    probability = m_pdf[bin];
    return bin;
}

float Distribution1D::sample_continuous(float u, float& density, std::size_t& bin) const {
    float probability = 0;
    bin = sample(u, probability);
    const float within = probability > 0 ? (u - m_cdf[bin]) / probability : 0.5f;
    density = probability * float(m_pdf.size());
    return (float(bin) + std::clamp(within, 0.0f, 0.99999994f)) / float(m_pdf.size());
}

Distribution2D::Distribution2D(const std::vector<float>& weights, int width, int height)
    : m_width(width), m_height(height) {
    std::vector<float> row_sums(std::size_t(height), 0.0f);
    for (int y = 0; y < height; ++y) {
        std::vector<float> row(weights.begin() + std::ptrdiff_t(y) * width,
                               weights.begin() + std::ptrdiff_t(y + 1) * width);
        m_rows.emplace_back(row);
        row_sums[std::size_t(y)] = m_rows.back().total();
    }
    m_marginal = Distribution1D(row_sums);
}

void Distribution2D::sample(float u1, float u2, float& u, float& v, float& density) const {
    float density_v = 0, density_u = 0;
    std::size_t row = 0, column = 0;
    v = m_marginal.sample_continuous(u2, density_v, row);
    u = m_rows[row].sample_continuous(u1, density_u, column);
    density = density_u * density_v;
}

float Distribution2D::density(float u, float v) const {
    const auto x = std::size_t(std::clamp(int(u * float(m_width)), 0, m_width - 1));
    const auto y = std::size_t(std::clamp(int(v * float(m_height)), 0, m_height - 1));
    return m_marginal.probability(y) * float(m_height) * m_rows[y].probability(x) * float(m_width);
}

}  // namespace lpe::render
