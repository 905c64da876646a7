// The multi-layer EXR writer, through OpenEXR's own API: linking OpenImageIO for this would cost
// every lpe-render process a quarter second of start-up (docs/performance.md).
#include "render/exr_output.h"

#include "lpe/output_file.h"

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStdIO.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <system_error>
#include <thread>

namespace lpe::render {

namespace {

Diagnostic error(const std::string& message) {
    return Diagnostic{Severity::Error, ErrorKind::SyntaxError, message, {}, {}};
}

/// The header OpenImageIO wrote before, attribute for attribute, so that every reader sees the
/// same file: zip compression, Rec.709 chromaticities, the capture date, the data window inside
/// the full frame, and the lpe:* and caller's string attributes.
Imf::Header make_header(const RenderedFrame& frame,
                        const std::vector<std::string>& names,
                        const ExrOptions& options) {
    const Crop w = frame.window;
    const Imath::Box2i display({0, 0}, {frame.width - 1, frame.height - 1});
    const Imath::Box2i data({w.x0, w.y0}, {w.x1 - 1, w.y1 - 1});
    Imf::Header header(display, data, 1.0f, Imath::V2f(0, 0), 1.0f, Imf::INCREASING_Y,
                       Imf::ZIP_COMPRESSION);
    // zlib level 4, OpenImageIO's choice, which this writer reproduces byte for byte.
    header.zipCompressionLevel() = 4;
    const Imf::PixelType type = options.half ? Imf::HALF : Imf::FLOAT;
    for (const std::string& name : names) {
        header.channels().insert(name, Imf::Channel(type));
    }
    // Rec.709 primaries, D65 white: what the renderer's RGB means.
    Imf::addChromaticities(header, Imf::Chromaticities({0.64f, 0.33f}, {0.30f, 0.60f},
                                                       {0.15f, 0.06f}, {0.3127f, 0.3290f}));
    // No capDate: the same render must give the same bytes (the project's determinism rule),
    // and the date a file was written is on the file already.
    header.insert("lpe:samples", Imf::IntAttribute(frame.samples));
    header.insert("lpe:partial", Imf::IntAttribute(frame.partial ? 1 : 0));
    header.insert("lpe:invalid_contributions",
                  Imf::IntAttribute(int(std::min<std::uint64_t>(frame.invalid, 0x7fffffff))));
    for (std::size_t a = 0; a < frame.aov_names.size(); ++a) {
        header.insert("lpe:aov:" + frame.aov_names[a],
                      Imf::StringAttribute(frame.aov_expressions[a]));
    }
    for (const auto& [key, value] : options.attributes) {
        header.insert(key, Imf::StringAttribute(value));
    }
    return header;
}

/// Writes interleaved float pixels (the data window's rows, `names.size()` values a pixel) to
/// `file`, as half floats when the header's channels are half. Returns why it failed.
std::optional<std::string> write_pixels(const std::filesystem::path& file,
                                        const Imf::Header& header,
                                        const std::vector<std::string>& names,
                                        const std::vector<float>& pixels,
                                        int threads) {
    // OpenEXR compresses blocks of lines in its global thread pool; its size is process-wide,
    // so it is set once. The bytes are the same for any count.
    static std::once_flag pool_once;
    const int workers = threads > 0 ? threads : int(std::thread::hardware_concurrency());
    std::call_once(pool_once, [workers] { Imf::setGlobalThreadCount(std::max(workers, 1)); });

    // OpenEXR converts between pixel types when reading, not when writing: half channels need
    // half values (rounded to nearest even, as OpenImageIO rounded them).
    const bool half = header.channels().begin().channel().type == Imf::HALF;
    std::vector<Imath::half> halves;
    if (half) {
        halves.assign(pixels.begin(), pixels.end());
    }
    const Imf::PixelType type = half ? Imf::HALF : Imf::FLOAT;
    const char* base = half ? reinterpret_cast<const char*>(halves.data())
                            : reinterpret_cast<const char*>(pixels.data());
    const std::size_t value_size = half ? sizeof(Imath::half) : sizeof(float);

    const Imath::Box2i& data = header.dataWindow();
    const std::size_t x_stride = names.size() * value_size;
    const std::size_t y_stride = x_stride * std::size_t(data.max.x - data.min.x + 1);
    Imf::FrameBuffer buffer;
    for (std::size_t c = 0; c < names.size(); ++c) {
        buffer.insert(names[c],
                      Imf::Slice::Make(type, base + c * value_size, data, x_stride, y_stride));
    }
    std::ofstream stream(file, std::ios::binary | std::ios::trunc);
    if (!stream) {
        return "cannot create '" + file.string() + "': " + std::strerror(errno);
    }
    try {
        // The line offset table is written when the OutputFile is destroyed, which swallows
        // errors; the stream's state still shows them.
        Imf::StdOFStream exr_stream(stream, file.c_str());
        Imf::OutputFile out(exr_stream, header, Imf::globalThreadCount());
        out.setFrameBuffer(buffer);
        out.writePixels(data.max.y - data.min.y + 1);
    } catch (const std::exception& e) {
        return std::string(e.what());
    }
    stream.close();
    if (!stream) {
        return std::string("the disk write failed");
    }
    return std::nullopt;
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

    // Half floats end at 65504; converting anything larger gives infinity, which no compositing
    // operation survives (a grade makes it NaN). A sun or a bright lamp seen directly exceeds it,
    // so half channels are clamped to the largest finite half instead: the pixel stays the
    // brightest value the file can hold.
    if (options.half) {
        constexpr float kHalfMax = 65504.0f;
        for (float& v : pixels) {
            v = std::clamp(v, -kHalfMax, kHalfMax);
        }
    }

    // Write beside the target, then rename over it.
    const std::filesystem::path target(path);
    if (const std::optional<std::string> problem = output_path_problem(path)) {
        return {error(path + ": " + *problem)};
    }
    const std::filesystem::path temporary = temporary_output_path(path, ".partial.exr");
    const Imf::Header header = make_header(frame, names, options);
    if (const std::optional<std::string> problem =
            write_pixels(temporary, header, names, pixels, options.threads)) {
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
        return {error(path + ": cannot write: " + *problem)};
    }
    std::error_code ec;
    std::filesystem::rename(temporary, target, ec);
    if (ec) {
        std::filesystem::remove(temporary, ec);
        return {error(path + ": cannot rename the finished file into place: " + ec.message())};
    }
    return {};
}

}  // namespace lpe::render
