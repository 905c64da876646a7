// glTF textures: samplers, and images loaded once each, from files with OpenImageIO or from
// the embedded bytes tinygltf kept, decoded with stb.
#include "gltf_context.h"
#include "texture_io.h"

#include <cctype>
#include <climits>
#include <filesystem>

namespace lpe::render::gltf {

namespace {

int hex_digit(char c) {
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    const int lower = std::tolower(static_cast<unsigned char>(c));
    return lower >= 'a' && lower <= 'f' ? lower - 'a' + 10 : -1;
}

/// URIs escape spaces and such as %20; file names do not.
std::string percent_decode(const std::string& uri) {
    std::string out;
    for (std::size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '%' && i + 2 < uri.size() && hex_digit(uri[i + 1]) >= 0
            && hex_digit(uri[i + 2]) >= 0) {
            out += static_cast<char>(hex_digit(uri[i + 1]) * 16 + hex_digit(uri[i + 2]));
            i += 2;
        } else {
            out += uri[i];
        }
    }
    return out;
}

std::string first_line(const std::string& text) {
    const std::string line = text.substr(0, text.find('\n'));
    return line.empty() ? std::string("unknown error") : line;
}

void check_sampler(LoadContext& ctx, int sampler, const std::string& where) {
    if (sampler < 0) {
        return;
    }
    if (static_cast<std::size_t>(sampler) >= ctx.model.samplers.size()) {
        ctx.error(where + ".sampler", "sampler " + std::to_string(sampler)
                                          + " does not exist (the file has "
                                          + std::to_string(ctx.model.samplers.size()) + ")");
        return;
    }
    const tinygltf::Sampler& s = ctx.model.samplers[static_cast<std::size_t>(sampler)];
    const std::string path = item_path("samplers", static_cast<std::size_t>(sampler));
    if (s.wrapS != TINYGLTF_TEXTURE_WRAP_REPEAT || s.wrapT != TINYGLTF_TEXTURE_WRAP_REPEAT) {
        ctx.warn_once("sampler wrap", path,
                      "sampler wrap modes other than REPEAT are ignored (textures repeat)");
    }
    if (s.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST) {
        ctx.warn_once("sampler filter", path + ".magFilter",
                      "NEAREST filtering is ignored (textures are filtered bilinearly)");
    }
}

std::shared_ptr<Texture> decode_embedded(LoadContext& ctx,
                                         const tinygltf::Image& image,
                                         int index,
                                         const std::string& where) {
    if (image.image.size() > static_cast<std::size_t>(INT_MAX)) {
        ctx.error(where, "the embedded image is too large");
        return nullptr;
    }
    tinygltf::Image decoded;
    std::string err, warn;
    if (!tinygltf::LoadImageData(&decoded, index, &err, &warn, 0, 0, image.image.data(),
                                 static_cast<int>(image.image.size()), nullptr)) {
        ctx.error(where, "cannot decode the embedded image: " + first_line(err),
                  {"embedded images must be PNG or JPEG (or another format stb reads)"});
        return nullptr;
    }
    DecodedPixels pixels;
    pixels.width = decoded.width;
    pixels.height = decoded.height;
    pixels.channels = decoded.component;
    pixels.bits = decoded.bits;
    pixels.data = decoded.image.data();
    pixels.size = decoded.image.size();
    auto texture = texture_from_pixels(pixels, ColorEncoding::Srgb, ctx.file + ": " + where);
    if (!texture) {
        ctx.error(where, texture.errors().front().message);
        return nullptr;
    }
    return std::move(texture).value();
}

/// Colour textures (base colour, emission) are the only ones read, and glTF says they are
/// sRGB-encoded.
std::shared_ptr<Texture> load_image(LoadContext& ctx, int index) {
    const tinygltf::Image& image = ctx.model.images[static_cast<std::size_t>(index)];
    const std::string where = item_path("images", static_cast<std::size_t>(index));
    if (!image.uri.empty()) {
        const std::filesystem::path relative(percent_decode(image.uri));
        const std::string path = relative.is_absolute() || ctx.base_dir.empty()
                                     ? relative.string()
                                     : (std::filesystem::path(ctx.base_dir) / relative).string();
        auto texture = read_texture_file(path, ColorEncoding::Srgb);
        if (!texture) {
            ctx.error(where + ".uri", texture.errors().front().message);
            return nullptr;
        }
        return std::move(texture).value();
    }
    if (image.as_is && !image.image.empty()) {
        return decode_embedded(ctx, image, index, where);
    }
    ctx.error(where, "the image has no data");
    return nullptr;
}

}  // namespace

int scene_texture(LoadContext& ctx, int texture, const std::string& where) {
    const tinygltf::Model& model = ctx.model;
    if (texture < 0 || static_cast<std::size_t>(texture) >= model.textures.size()) {
        ctx.error(where + ".index", "texture " + std::to_string(texture)
                                        + " does not exist (the file has "
                                        + std::to_string(model.textures.size()) + ")");
        return -1;
    }
    const tinygltf::Texture& t = model.textures[static_cast<std::size_t>(texture)];
    const std::string path = item_path("textures", static_cast<std::size_t>(texture));
    check_sampler(ctx, t.sampler, path);
    if (t.source < 0) {
        // KTX2 and WebP textures name their image in an extension only.
        ctx.warn(path, "the texture has no source image this loader can read; it is ignored");
        return -1;
    }
    if (static_cast<std::size_t>(t.source) >= model.images.size()) {
        ctx.error(path + ".source", "image " + std::to_string(t.source)
                                        + " does not exist (the file has "
                                        + std::to_string(model.images.size()) + ")");
        return -1;
    }
    // Failures are remembered too, so that a broken image is reported once.
    const auto cached = ctx.texture_of_image.find(t.source);
    if (cached != ctx.texture_of_image.end()) {
        return cached->second;
    }
    int index = -1;
    if (auto loaded = load_image(ctx, t.source)) {
        index = static_cast<int>(ctx.scene.textures.size());
        ctx.scene.textures.push_back(std::move(loaded));
    }
    ctx.texture_of_image.emplace(t.source, index);
    return index;
}

}  // namespace lpe::render::gltf
