// The layers EXR writer, through OpenImageIO.
#include "comp/layers_exr.h"

#include <OpenImageIO/imageio.h>

#include <filesystem>

namespace lpe::comp {

std::vector<Diagnostic> write_layers_exr(const std::string& path,
                                         const PathLogInfo& info,
                                         const std::vector<LogValue>& beauty,
                                         const std::vector<float>& alpha,
                                         const std::vector<Layer>& layers,
                                         bool half) {
    auto error = [&](const std::string& message) {
        return std::vector<Diagnostic>{
            Diagnostic{Severity::Error, ErrorKind::SyntaxError, path + ": " + message, {}, {}}};
    };
    std::vector<std::string> names{"R", "G", "B", "A"};
    for (const Layer& layer : layers) {
        for (const char* c : {".R", ".G", ".B"}) {
            names.push_back(layer.name + c);
        }
    }
    const int width = info.window_width(), height = info.window_height();
    const int channels = int(names.size());
    OIIO::ImageSpec spec(width, height, channels,
                         half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
    spec.x = info.x0, spec.y = info.y0;
    spec.full_x = 0, spec.full_y = 0;
    spec.full_width = info.width, spec.full_height = info.height;
    spec.channelnames = names;
    spec.alpha_channel = 3;
    spec.attribute("compression", "zip");
    spec.attribute("oiio:ColorSpace", "lin_rec709");
    const float chromaticities[8] = {0.64f, 0.33f, 0.30f, 0.60f, 0.15f, 0.06f, 0.3127f, 0.3290f};
    spec.attribute("chromaticities", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 8), chromaticities);
    spec.attribute("lpe:samples", info.samples());
    spec.attribute("lpe:scene", info.scene);
    spec.attribute("Software", "lpe-comp 0.1.0");
    for (const Layer& layer : layers) {
        spec.attribute("lpe:aov:" + layer.name, layer.expression);
    }
    const float n = float(std::max(info.samples(), 1));
    std::vector<float> pixels(info.window_pixels() * std::size_t(channels));
    for (std::size_t p = 0; p < info.window_pixels(); ++p) {
        float* out = &pixels[p * std::size_t(channels)];
        out[0] = beauty[p].r / n, out[1] = beauty[p].g / n, out[2] = beauty[p].b / n,
        out[3] = alpha[p] / n;
        int c = 4;
        for (const Layer& layer : layers) {
            out[c++] = layer.image[p].r / n, out[c++] = layer.image[p].g / n,
            out[c++] = layer.image[p].b / n;
        }
    }
    const std::filesystem::path target(path);
    const std::filesystem::path temporary =
        target.parent_path() / ("." + target.filename().string() + ".partial.exr");
    auto out = OIIO::ImageOutput::create("exr");
    if (!out || !out->open(temporary.string(), spec)) {
        return error("cannot write: " + (out ? out->geterror() : OIIO::geterror()));
    }
    const bool written = out->write_image(OIIO::TypeDesc::FLOAT, pixels.data());
    const bool closed = out->close();
    std::error_code ec;
    if (!written || !closed) {
        std::filesystem::remove(temporary, ec);
        return error("cannot write: " + out->geterror());
    }
    std::filesystem::rename(temporary, target, ec);
    if (ec) {
        std::filesystem::remove(temporary, ec);
        return error("cannot rename the finished file into place: " + ec.message());
    }
    return {};
}

}  // namespace lpe::comp
