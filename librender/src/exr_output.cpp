// A rendered frame as a multi-layer EXR: the means per pixel of the beauty, the AOVs and the
// data layers, written by libexr (OpenEXR's own API: linking OpenImageIO for this would cost
// every lpe-render process a quarter second of start-up, docs/performance.md).
#include "render/exr_output.h"

#include "exr/exr_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace lpe::render {

namespace {

Diagnostic error(const std::string& message) {
    return Diagnostic{Severity::Error, ErrorKind::SyntaxError, message, {}, {}};
}

}  // namespace

std::vector<Diagnostic> write_exr(const RenderedFrame& frame,
                                  const std::string& path,
                                  const ExrOptions& options) {
    const Crop w = frame.window;
    const int width = w.x1 - w.x0, height = w.y1 - w.y0;
    std::vector<std::string> names{"R", "G", "B", "A"};
    for (const std::string& aov : frame.aov_names) {
        for (const char* c : {".R", ".G", ".B"}) {
            names.push_back(aov + c);
        }
    }
    if (options.variance) {
        for (const char* c : {"variance.R", "variance.G", "variance.B"}) {
            names.emplace_back(c);
        }
    }
    if (options.data) {
        for (const char* c : {"depth.Z", "N.X", "N.Y", "N.Z", "albedo.R", "albedo.G", "albedo.B"}) {
            names.emplace_back(c);
        }
    }
    const int channels = int(names.size());

    // Means per pixel; unrendered pixels of a partial frame stay 0.
    std::vector<float> pixels(std::size_t(width) * std::size_t(height) * std::size_t(channels),
                              0.0f);
    const float n = float(std::max(frame.samples, 1));
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const std::size_t p =
                std::size_t(y + w.y0) * std::size_t(frame.width) + std::size_t(x + w.x0);
            float* out = &pixels[(std::size_t(y) * std::size_t(width) + std::size_t(x))
                                 * std::size_t(channels)];
            if (!frame.done[p]) {
                continue;
            }
            const Rgb mean = frame.beauty[p] / n;
            out[0] = mean.r, out[1] = mean.g, out[2] = mean.b;
            out[3] = frame.alpha[p] / n;
            int c = 4;
            for (const std::vector<Rgb>& aov : frame.aovs) {
                const Rgb m = aov[p] / n;
                out[c++] = m.r, out[c++] = m.g, out[c++] = m.b;
            }
            if (options.variance) {
                // Variance of the mean: (E[x^2] - E[x]^2) / (n - 1).
                const Rgb second = frame.beauty_squares[p] / n;
                const float k = frame.samples > 1 ? 1.0f / float(frame.samples - 1) : 0.0f;
                out[c++] = std::max(0.0f, (second.r - mean.r * mean.r) * k);
                out[c++] = std::max(0.0f, (second.g - mean.g * mean.g) * k);
                out[c++] = std::max(0.0f, (second.b - mean.b * mean.b) * k);
            }
            if (options.data) {
                // Averages over the samples that hit something: coverage-weighted means would
                // blend depth with the background at silhouettes, which no compositor wants.
                const float hits = frame.alpha[p];
                const float inv = hits > 0 ? 1.0f / hits : 0.0f;
                out[c++] = frame.depth[p] * inv;
                const Vec3 nsum = frame.normal[p];
                const float len = std::sqrt(dot(nsum, nsum));
                const Vec3 normal = len > 0 ? nsum / len : Vec3{};
                out[c++] = normal.x, out[c++] = normal.y, out[c++] = normal.z;
                const Rgb a = frame.albedo[p] * inv;
                out[c++] = a.r, out[c++] = a.g, out[c++] = a.b;
            }
        }
    }

    exr::ExrImage image;
    image.full_width = frame.width, image.full_height = frame.height;
    image.x0 = w.x0, image.y0 = w.y0, image.x1 = w.x1, image.y1 = w.y1;
    image.channels = std::move(names);
    image.pixels = std::move(pixels);
    image.half = options.half;
    image.threads = options.threads;
    image.ints = {
        {"lpe:samples", frame.samples},
        {"lpe:partial", frame.partial ? 1 : 0},
        {"lpe:invalid_contributions", int(std::min<std::uint64_t>(frame.invalid, 0x7fffffff))}};
    for (std::size_t a = 0; a < frame.aov_names.size(); ++a) {
        image.strings.emplace_back("lpe:aov:" + frame.aov_names[a], frame.aov_expressions[a]);
    }
    image.strings.insert(image.strings.end(), options.attributes.begin(), options.attributes.end());
    if (const std::optional<std::string> problem = exr::write_exr_image(path, image)) {
        return {error(path + ": " + *problem)};
    }
    return {};
}

}  // namespace lpe::render
