// Reading images into Textures: files through OpenImageIO (in the image reader module, loaded on
// the first file), embedded glTF images from the pixels stb decoded; sRGB-encoded integer data
// becomes linear on the way in.
#pragma once

#include "lpe/diagnostic.h"
#include "render/scene.h"

#include <cstddef>
#include <memory>
#include <string>

namespace lpe::render {

/// How an image's integer values encode colour. Floating-point images (.exr, .hdr) hold linear
/// values whatever this says, so only 8- and 16-bit data is ever decoded.
enum class ColorEncoding { Linear, Srgb };

/// Reads subimage 0, mip level 0 of `path` with OpenImageIO as linear float RGB or RGBA: gray
/// becomes RGB, gray + alpha RGBA, channels past RGBA are dropped; alpha is never decoded.
/// Errors say "cannot read '<path>': <reason>" with no file prefix; the caller adds its own. The
/// first call loads the image reader module; if it cannot, every call says why.
Expected<std::shared_ptr<Texture>> read_texture_file(const std::string& path,
                                                     ColorEncoding encoding);

/// Pixels already decoded by tinygltf's stb: rows top to bottom, channels interleaved.
struct DecodedPixels {
    int width = 0;
    int height = 0;
    int channels = 0;  ///< 1 to 4
    int bits = 8;      ///< 8 or 16 bits per channel, native byte order
    const unsigned char* data = nullptr;
    std::size_t size = 0;  ///< bytes at `data`
};

/// Converts decoded pixels to a texture whose `path` is `name` (for messages). Errors for
/// inconsistent sizes, with no file prefix.
Expected<std::shared_ptr<Texture>> texture_from_pixels(const DecodedPixels& pixels,
                                                       ColorEncoding encoding,
                                                       const std::string& name);

}  // namespace lpe::render
