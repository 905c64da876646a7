// The layers EXR writer (libexr, OpenEXR's API) and reader (OpenImageIO, which reads what
// other renderers write).
#include "comp/layers_exr.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>

#include "exr/exr_writer.h"

namespace lpe::comp {

namespace {

Diagnostic file_error(const std::string& path, const std::string& message) {
    return Diagnostic{Severity::Error, ErrorKind::BadFile, path + ": " + message, {}, {}};
}

// Which colour component a channel suffix names, or -1. Nuke and EXR spell them R/G/B; some
// writers use r/g/b or red/green/blue.
int component(const std::string& suffix) {
    static const std::map<std::string, int> names{{"R", 0},   {"G", 1},     {"B", 2},
                                                  {"r", 0},   {"g", 1},     {"b", 2},
                                                  {"red", 0}, {"green", 1}, {"blue", 2}};
    const auto it = names.find(suffix);
    return it == names.end() ? -1 : it->second;
}

}  // namespace

const ExrLayer* LayersImage::find(const std::string& name) const {
    for (const ExrLayer& layer : layers) {
        if (layer.name == name) {
            return &layer;
        }
    }
    return nullptr;
}

std::vector<Diagnostic> write_layers_exr(const std::string& path,
                                         const LayersImage& image,
                                         bool half,
                                         const ProgressFn& progress) {
    const int width = image.beauty.width, height = image.beauty.height;
    for (const ExrLayer& layer : image.layers) {
        if (layer.image.width != width || layer.image.height != height) {
            return {file_error(path, "layer '" + layer.name + "' is "
                                         + std::to_string(layer.image.width) + "x"
                                         + std::to_string(layer.image.height) + ", the beauty "
                                         + std::to_string(width) + "x" + std::to_string(height))};
        }
    }
    const bool has_alpha = !image.alpha.empty();
    std::vector<std::string> names{"R", "G", "B"};
    if (has_alpha) {
        names.push_back("A");
    }
    for (const ExrLayer& layer : image.layers) {
        for (const char* c : {".R", ".G", ".B"}) {
            names.push_back(layer.name + c);
        }
    }
    const int channels = int(names.size());
    exr::ExrImage out;
    out.full_width = image.frame.full_width, out.full_height = image.frame.full_height;
    out.x0 = image.frame.x0, out.y0 = image.frame.y0;
    out.x1 = image.frame.x0 + width, out.y1 = image.frame.y0 + height;
    out.half = half;
    if (!image.colour_space.empty()) {
        out.strings.emplace_back("lpe:colorspace", image.colour_space);
    }
    // EXR stores channels in alphabetical order; this keeps the order the layers were given.
    std::string order;
    for (const ExrLayer& layer : image.layers) {
        order += (order.empty() ? "" : ",") + layer.name;
    }
    out.strings.emplace_back("lpe:layers", order);
    out.strings.emplace_back("Software", "lpe 0.1.0");
    if (image.samples > 0) {
        out.ints.emplace_back("lpe:samples", image.samples);
    }
    for (const std::string& attribute : image.attributes) {
        const std::size_t eq = attribute.find('=');
        out.strings.emplace_back(attribute.substr(0, eq), eq == std::string::npos
                                                              ? std::string()
                                                              : attribute.substr(eq + 1));
    }
    for (const ExrLayer& layer : image.layers) {
        if (!layer.expression.empty()) {
            out.strings.emplace_back("lpe:aov:" + layer.name, layer.expression);
        }
        if (!layer.description.empty()) {
            out.strings.emplace_back("lpe:description:" + layer.name, layer.description);
        }
    }
    out.pixels.resize(image.beauty.pixel_count() * std::size_t(channels));
    for (std::size_t p = 0; p < image.beauty.pixel_count(); ++p) {
        float* to = &out.pixels[p * std::size_t(channels)];
        std::copy_n(&image.beauty.rgb[3 * p], 3, to);
        int c = 3;
        if (has_alpha) {
            to[c++] = image.alpha[p];
        }
        for (const ExrLayer& layer : image.layers) {
            std::copy_n(&layer.image.rgb[3 * p], 3, to + c);
            c += 3;
        }
    }
    out.channels = std::move(names);
    if (const std::optional<std::string> problem = exr::write_exr_image(path, out, progress)) {
        return {file_error(path, *problem)};
    }
    return {};
}

Expected<LayersImage> read_layers_exr(const std::string& path) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        std::string why = OIIO::geterror();
        return file_error(path, "cannot read as an image: " + (why.empty() ? "unknown" : why));
    }
    LayersImage result;
    const OIIO::ImageSpec first = in->spec();
    const int width = first.width, height = first.height;
    result.frame = Frame{first.full_width, first.full_height, first.x, first.y};
    // lpe's own tag first; OpenImageIO's guess ("Linear" for any EXR) otherwise.
    result.colour_space =
        first.get_string_attribute("lpe:colorspace", first.get_string_attribute("oiio:ColorSpace"));
    result.samples = first.get_int_attribute("lpe:samples", 0);
    result.beauty = RgbImage(width, height);
    bool beauty_found[3] = {false, false, false};
    // Layers by name, in the order their first channel appears.
    std::vector<std::string> order;
    std::map<std::string, std::pair<ExrLayer, int>> found;  // layer, mask of components seen

    for (int subimage = 0; in->seek_subimage(subimage, 0); ++subimage) {
        const OIIO::ImageSpec& spec = in->spec();
        if (spec.deep) {
            return file_error(path,
                              "is a deep image; lpe reads flat layers (a path log holds "
                              "the deep data)");
        }
        if (spec.width != width || spec.height != height || spec.x != first.x
            || spec.y != first.y) {
            return file_error(
                path, "part " + std::to_string(subimage) + " has another data window than part 0");
        }
        // A multi-part file may name a part and leave its channels bare (R G B).
        const std::string part = subimage > 0 ? spec.get_string_attribute("name") : "";
        std::vector<float> pixels(std::size_t(width) * height * spec.nchannels);
        if (!in->read_image(subimage, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data())) {
            return file_error(path, "cannot read its pixels: " + in->geterror());
        }
        for (int c = 0; c < spec.nchannels; ++c) {
            std::string name = spec.channelnames[c];
            if (!part.empty() && name.find('.') == std::string::npos) {
                name = part + "." + name;
            }
            const std::size_t dot = name.rfind('.');
            const std::string layer = dot == std::string::npos ? "" : name.substr(0, dot);
            const std::string suffix = dot == std::string::npos ? name : name.substr(dot + 1);
            const int k = component(suffix);
            const bool is_alpha = layer.empty() && (suffix == "A" || suffix == "a");
            if (is_alpha) {
                result.alpha.resize(std::size_t(width) * height);
                for (std::size_t p = 0; p < result.alpha.size(); ++p) {
                    result.alpha[p] = pixels[p * spec.nchannels + c];
                }
                continue;
            }
            if (k < 0) {
                result.skipped.push_back(name);
                continue;
            }
            RgbImage* target = nullptr;
            if (layer.empty()) {
                target = &result.beauty;
                beauty_found[k] = true;
            } else {
                auto [it, inserted] = found.try_emplace(layer);
                if (inserted) {
                    order.push_back(layer);
                    it->second.first.name = layer;
                    it->second.first.image = RgbImage(width, height);
                    it->second.second = 0;
                }
                it->second.second |= 1 << k;
                target = &it->second.first.image;
            }
            for (std::size_t p = 0; p < target->pixel_count(); ++p) {
                target->rgb[3 * p + k] = pixels[p * spec.nchannels + c];
            }
        }
    }
    if (!(beauty_found[0] && beauty_found[1] && beauty_found[2])) {
        return file_error(path, "has no beauty: lpe needs the channels R, G and B");
    }
    // The writer's layer order when it recorded one, then whatever else the file holds.
    std::vector<std::string> ordered;
    std::stringstream recorded(first.get_string_attribute("lpe:layers"));
    for (std::string name; std::getline(recorded, name, ',');) {
        if (found.count(name) && std::find(ordered.begin(), ordered.end(), name) == ordered.end()) {
            ordered.push_back(name);
        }
    }
    for (const std::string& name : order) {
        if (std::find(ordered.begin(), ordered.end(), name) == ordered.end()) {
            ordered.push_back(name);
        }
    }
    for (const std::string& name : ordered) {
        auto& [layer, mask] = found.at(name);
        if (mask != 7) {
            // A lone channel (depth.Z, a mask) is not a colour layer: set it aside, say so.
            for (int k = 0; k < 3; ++k) {
                if (mask & (1 << k)) {
                    result.skipped.push_back(name + "." + "RGB"[k]);
                }
            }
            continue;
        }
        if (in->seek_subimage(0, 0)) {
            layer.expression = in->spec().get_string_attribute("lpe:aov:" + name);
            layer.description = in->spec().get_string_attribute("lpe:description:" + name);
        }
        result.layers.push_back(std::move(layer));
    }
    return result;
}

Frame log_frame(const PathLogInfo& info) {
    return Frame{info.width, info.height, info.x0, info.y0};
}

RgbImage log_image(const PathLogInfo& info, const std::vector<LogValue>& sums) {
    RgbImage image(info.window_width(), info.window_height());
    const float n = float(std::max(info.samples(), 1));
    for (std::size_t p = 0; p < sums.size() && p < image.pixel_count(); ++p) {
        image.rgb[3 * p] = sums[p].r / n;
        image.rgb[3 * p + 1] = sums[p].g / n;
        image.rgb[3 * p + 2] = sums[p].b / n;
    }
    return image;
}

}  // namespace lpe::comp
