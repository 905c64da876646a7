// The image reader module: OpenImageIO behind the C interface of image_reader_abi.h. It is a
// separate shared module, opened with dlopen on the first image file, because OpenImageIO on
// Debian maps some 250 libraries and costs a quarter second before main() in every process
// that links it, whether it reads an image or not.
#include "image_reader_abi.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstring>
#include <exception>
#include <string>

namespace {

void set_error(char* error, std::size_t error_size, const std::string& message) {
    if (error == nullptr || error_size == 0) {
        return;
    }
    const std::size_t n = std::min(message.size(), error_size - 1);
    std::memcpy(error, message.data(), n);
    error[n] = '\0';
}

int read_image(const char* path,
               LpeImageDestination destination,
               void* context,
               char* error,
               std::size_t error_size) {
    // PNG and TIFF keep colour and alpha apart, as glTF means them; without this hint
    // OpenImageIO would premultiply the colour on reading.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto input = OIIO::ImageInput::open(path, &config);
    if (!input) {
        set_error(error, error_size, OIIO::geterror());
        return kLpeImageFailed;
    }
    const OIIO::ImageSpec& spec = input->spec();
    LpeImageLayout layout{};
    layout.width = spec.width;
    layout.height = spec.height;
    layout.channels = spec.nchannels;
    layout.alpha_channel = spec.alpha_channel;
    layout.is_float = spec.format.is_floating_point() ? 1 : 0;
    layout.is_8bit = spec.format == OIIO::TypeDesc::UINT8 ? 1 : 0;
    float* values = destination(context, &layout);
    if (values == nullptr) {
        return kLpeImageRefused;
    }
    const int channels = std::min(spec.nchannels, 4);
    if (!input->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, values)) {
        set_error(error, error_size, input->geterror());
        return kLpeImageFailed;
    }
    input->close();
    return kLpeImageRead;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) int lpe_read_image_v1(
    const char* path,
    LpeImageDestination destination,
    void* context,
    char* error,
    std::size_t error_size) {
    try {
        return read_image(path, destination, context, error, error_size);
    } catch (const std::exception& e) {
        set_error(error, error_size, e.what());
    } catch (...) {
        set_error(error, error_size, "unknown error");
    }
    return kLpeImageFailed;
}

// The loader checks the type through the typedef; this makes the compiler check it too.
[[maybe_unused]] static constexpr LpeReadImage kSignatureCheck = &lpe_read_image_v1;
