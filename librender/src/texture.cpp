// Texture lookups (bilinear, repeat wrapping) and reading images into linear float textures.
#include "image_reader.h"
#include "texture_io.h"

#include "render/scene.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <limits>
#include <utility>
#include <vector>

namespace lpe::render {

namespace {

/// The four texels around a lookup, as offsets into Texture::texels, and the blend weights.
struct Footprint {
    std::size_t i00 = 0, i10 = 0, i01 = 0, i11 = 0;
    float fx = 0, fy = 0;
};

Footprint footprint(const Texture& texture, float u, float v) {
    // Repeat wrapping keeps only the fraction, before scaling, so that huge coordinates cannot
    // overflow the integer texel indices; a non-finite coordinate reads the first texel.
    u = std::isfinite(u) ? u - std::floor(u) : 0.0f;
    v = std::isfinite(v) ? v - std::floor(v) : 0.0f;
    // Texel centres sit at half-integers: x in [-0.5, width - 0.5].
    const float x = u * static_cast<float>(texture.width) - 0.5f;
    const float y = v * static_cast<float>(texture.height) - 0.5f;
    const float x_floor = std::floor(x), y_floor = std::floor(y);
    int x0 = static_cast<int>(x_floor), y0 = static_cast<int>(y_floor);
    x0 = x0 < 0 ? texture.width - 1 : std::min(x0, texture.width - 1);
    y0 = y0 < 0 ? texture.height - 1 : std::min(y0, texture.height - 1);
    const int x1 = x0 + 1 == texture.width ? 0 : x0 + 1;
    const int y1 = y0 + 1 == texture.height ? 0 : y0 + 1;

    const auto offset = [&](int px, int py) {
        return (static_cast<std::size_t>(py) * static_cast<std::size_t>(texture.width)
                + static_cast<std::size_t>(px))
               * static_cast<std::size_t>(texture.channels);
    };
    return {offset(x0, y0), offset(x1, y0), offset(x0, y1),
            offset(x1, y1), x - x_floor,    y - y_floor};
}

float blend(const Texture& texture, const Footprint& f, int channel) {
    const float* t = texture.texels.data();
    const float top = t[f.i00 + channel] * (1 - f.fx) + t[f.i10 + channel] * f.fx;
    const float bottom = t[f.i01 + channel] * (1 - f.fx) + t[f.i11 + channel] * f.fx;
    return top * (1 - f.fy) + bottom * f.fy;
}

bool is_valid(const Texture& texture) {
    return texture.width > 0 && texture.height > 0
           && (texture.channels == 3 || texture.channels == 4)
           && texture.texels.size()
                  == static_cast<std::size_t>(texture.width)
                         * static_cast<std::size_t>(texture.height)
                         * static_cast<std::size_t>(texture.channels);
}

float srgb_to_linear(float v) {
    return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

/// sRGB decoding of the 256 values an 8-bit channel can hold, the common case.
const std::array<float, 256>& srgb_table_8bit() {
    static const std::array<float, 256> table = [] {
        std::array<float, 256> t{};
        for (int i = 0; i < 256; ++i) {
            t[static_cast<std::size_t>(i)] = srgb_to_linear(static_cast<float>(i) / 255.0f);
        }
        return t;
    }();
    return table;
}

/// How a source image's channels map onto RGB(A), and how its colour values are decoded.
struct SourceLayout {
    int width = 0;
    int height = 0;
    int channels = 0;        ///< in the source
    int alpha_channel = -1;  ///< -1: opaque
    bool decode_srgb = false;
    bool from_8bit = false;  ///< values are k / 255, so the table applies
};

float decode(float value, const SourceLayout& layout) {
    if (!layout.decode_srgb) {
        return value;
    }
    if (layout.from_8bit) {
        const long k = std::lround(std::clamp(value, 0.0f, 1.0f) * 255.0f);
        return srgb_table_8bit()[static_cast<std::size_t>(k)];
    }
    return srgb_to_linear(value);
}

/// Builds RGB(A) texels from interleaved float source values. An alpha channel that is 1
/// everywhere is dropped: it carries nothing and costs a quarter of the memory.
std::shared_ptr<Texture> make_texture(const SourceLayout& layout,
                                      const std::vector<float>& source,
                                      std::string path) {
    const std::size_t pixels =
        static_cast<std::size_t>(layout.width) * static_cast<std::size_t>(layout.height);
    const std::size_t n = static_cast<std::size_t>(layout.channels);
    bool opaque = true;
    if (layout.alpha_channel >= 0) {
        for (std::size_t p = 0; p < pixels && opaque; ++p) {
            opaque = source[p * n + static_cast<std::size_t>(layout.alpha_channel)] == 1.0f;
        }
    }

    auto texture = std::make_shared<Texture>();
    texture->width = layout.width;
    texture->height = layout.height;
    texture->channels = opaque ? 3 : 4;
    texture->path = std::move(path);
    texture->texels.resize(pixels * static_cast<std::size_t>(texture->channels));
    float* out = texture->texels.data();
    for (std::size_t p = 0; p < pixels; ++p) {
        const float* in = source.data() + p * n;
        // Gray sources (one channel, or gray + alpha) repeat their first channel.
        const std::size_t g = layout.channels >= 3 ? 1 : 0, b = layout.channels >= 3 ? 2 : 0;
        *out++ = decode(in[0], layout);
        *out++ = decode(in[g], layout);
        *out++ = decode(in[b], layout);
        if (!opaque) {
            *out++ = in[layout.alpha_channel];
        }
    }
    return texture;
}

Diagnostic read_error(const std::string& path, const std::string& reason) {
    Diagnostic d;
    d.kind = ErrorKind::SyntaxError;
    d.message = "cannot read '" + path + "': " + reason;
    return d;
}

/// OpenImageIO's messages can span lines; the first carries the reason.
std::string first_line(std::string text) {
    const auto end = text.find('\n');
    if (end != std::string::npos) {
        text.resize(end);
    }
    return text.empty() ? std::string("unknown error") : text;
}

/// Where the image reader module puts a file's pixels: it asks once it knows the layout, so that
/// the size check and the buffer stay on this side.
struct TexelDestination {
    ColorEncoding encoding = ColorEncoding::Linear;
    SourceLayout layout;
    std::vector<float> values;
    std::string refusal;  ///< why allocate_texels returned null
};

/// The module's LpeImageDestination. Nothing may throw into the module: failures are refusals.
float* allocate_texels(void* context, const LpeImageLayout* file) {
    auto& d = *static_cast<TexelDestination*>(context);
    try {
        constexpr long long kMaxTexels = 1LL << 31;
        if (file->width <= 0 || file->height <= 0 || file->channels <= 0
            || static_cast<long long>(file->width) * file->height * file->channels > kMaxTexels) {
            d.refusal = "unsupported image size " + std::to_string(file->width) + "x"
                        + std::to_string(file->height) + " with " + std::to_string(file->channels)
                        + " channels";
            return nullptr;
        }
        d.layout.width = file->width;
        d.layout.height = file->height;
        d.layout.channels = std::min(file->channels, 4);
        d.layout.alpha_channel = file->alpha_channel >= 0 && file->alpha_channel < 4
                                     ? file->alpha_channel
                                     : (d.layout.channels == 2 ? 1 : -1);
        d.layout.decode_srgb = d.encoding == ColorEncoding::Srgb && file->is_float == 0;
        d.layout.from_8bit = file->is_8bit != 0;
        d.values.resize(static_cast<std::size_t>(file->width)
                        * static_cast<std::size_t>(file->height)
                        * static_cast<std::size_t>(d.layout.channels));
        return d.values.data();
    } catch (const std::exception& e) {
        d.refusal = e.what();
        return nullptr;
    }
}

}  // namespace

Rgb Texture::sample(float u, float v) const {
    if (!is_valid(*this)) {
        return Rgb(0.0f);
    }
    const Footprint f = footprint(*this, u, v);
    return {blend(*this, f, 0), blend(*this, f, 1), blend(*this, f, 2)};
}

float Texture::alpha(float u, float v) const {
    if (channels != 4 || !is_valid(*this)) {
        return 1.0f;
    }
    return blend(*this, footprint(*this, u, v), 3);
}

Expected<std::shared_ptr<Texture>> read_texture_file(const std::string& path,
                                                     ColorEncoding encoding) {
    const ImageReader& reader = image_reader();
    if (reader.read == nullptr) {
        return read_error(path, reader.error);
    }
    TexelDestination destination;
    destination.encoding = encoding;
    char error[1024] = "";
    switch (reader.read(path.c_str(), allocate_texels, &destination, error, sizeof error)) {
        case kLpeImageRead:
            break;
        case kLpeImageRefused:
            return read_error(path, destination.refusal);
        default:
            return read_error(path, first_line(error));
    }
    try {
        return make_texture(destination.layout, destination.values, path);
    } catch (const std::exception& e) {
        return read_error(path, e.what());
    }
}

Expected<std::shared_ptr<Texture>> texture_from_pixels(const DecodedPixels& pixels,
                                                       ColorEncoding encoding,
                                                       const std::string& name) {
    const std::size_t bytes_per_value = pixels.bits == 16 ? 2 : 1;
    if (pixels.width <= 0 || pixels.height <= 0 || pixels.channels < 1 || pixels.channels > 4
        || (pixels.bits != 8 && pixels.bits != 16) || pixels.data == nullptr) {
        return read_error(name, "the decoded image has an unsupported layout");
    }
    const std::size_t count = static_cast<std::size_t>(pixels.width)
                              * static_cast<std::size_t>(pixels.height)
                              * static_cast<std::size_t>(pixels.channels);
    if (pixels.size < count * bytes_per_value) {
        return read_error(name, "the decoded image is shorter than its size says");
    }

    std::vector<float> values(count);
    for (std::size_t i = 0; i < count; ++i) {
        if (bytes_per_value == 2) {
            std::uint16_t v = 0;
            std::memcpy(&v, pixels.data + 2 * i, 2);
            values[i] = static_cast<float>(v) / 65535.0f;
        } else {
            values[i] = static_cast<float>(pixels.data[i]) / 255.0f;
        }
    }
    SourceLayout layout;
    layout.width = pixels.width;
    layout.height = pixels.height;
    layout.channels = pixels.channels;
    layout.alpha_channel = pixels.channels == 4 ? 3 : (pixels.channels == 2 ? 1 : -1);
    layout.decode_srgb = encoding == ColorEncoding::Srgb;
    layout.from_8bit = pixels.bits == 8;
    return make_texture(layout, values, name);
}

}  // namespace lpe::render
