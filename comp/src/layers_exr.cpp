// The layers EXR writer and reader, through libexr (OpenEXR's API).
#include "comp/layers_exr.h"

#include "exr/exr_reader.h"
#include "exr/exr_writer.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>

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

// What the file says its pixels are: lpe's own tag, else the primaries of its chromaticities.
// EXR's default primaries, when the attribute is absent, are Rec.709's, which OpenImageIO (and
// lpe before it) called "Linear"; ACES's AP0 and AP1 are named as OCIO configs name them.
// Other primaries are left untagged: the comp then says it assumes its working space.
std::string tagged_colour_space(const exr::ExrPart& part) {
    if (const auto tag = part.strings.find("lpe:colorspace"); tag != part.strings.end()) {
        return tag->second;
    }
    if (!part.chromaticities) {
        return "Linear";
    }
    struct Primaries {
        const char* name;
        float xy[8];
    };
    static const Primaries known[] = {
        {"Linear", {0.64f, 0.33f, 0.30f, 0.60f, 0.15f, 0.06f, 0.3127f, 0.3290f}},
        {"ACEScg", {0.713f, 0.293f, 0.165f, 0.830f, 0.128f, 0.044f, 0.32168f, 0.33767f}},
        {"ACES2065-1", {0.7347f, 0.2653f, 0.0f, 1.0f, 0.0001f, -0.077f, 0.32168f, 0.33767f}},
    };
    for (const Primaries& p : known) {
        bool same = true;
        for (int i = 0; i < 8; ++i) {
            same = same && std::abs((*part.chromaticities)[std::size_t(i)] - p.xy[i]) < 1e-3f;
        }
        if (same) {
            return p.name;
        }
    }
    return "";
}

// A data window [x0, x1) x [y0, y1) in the file's pixel coordinates.
struct Window {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int width() const { return x1 - x0; }
    int height() const { return y1 - y0; }
};

// The window that holds every part's data window. Parts may each have their own (Arnold's
// autocrop writes each AOV's bounding box); Nuke reads them into the union, and so does lpe.
// A part with no colour channel (ids only) adds no pixels, so it does not widen the union.
Window union_window(const std::vector<exr::ExrPart>& parts) {
    std::optional<Window> w;
    for (const exr::ExrPart& part : parts) {
        if (part.channels.empty()) {
            continue;
        }
        if (!w) {
            w = Window{part.x0, part.y0, part.x1, part.y1};
        }
        w->x0 = std::min(w->x0, part.x0), w->y0 = std::min(w->y0, part.y0);
        w->x1 = std::max(w->x1, part.x1), w->y1 = std::max(w->y1, part.y1);
    }
    const exr::ExrPart& first = parts.front();
    return w ? *w : Window{first.x0, first.y0, first.x1, first.y1};
}

// Copies channel `c` of `part` into `target`, `stride` floats a pixel over `window`'s rows;
// what lies outside the part's own window is left as it is (zero).
void place_channel(const exr::ExrPart& part,
                   std::size_t c,
                   const Window& window,
                   float* target,
                   std::size_t stride) {
    const std::size_t n = part.channels.size();
    const std::size_t part_width = std::size_t(part.x1 - part.x0);
    for (int y = part.y0; y < part.y1; ++y) {
        const float* from = part.pixels.data() + std::size_t(y - part.y0) * part_width * n + c;
        float* to = target
                    + (std::size_t(y - window.y0) * std::size_t(window.width())
                       + std::size_t(part.x0 - window.x0))
                          * stride;
        for (std::size_t x = 0; x < part_width; ++x) {
            to[x * stride] = from[x * n];
        }
    }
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
    out.full_x0 = image.frame.full_x0, out.full_y0 = image.frame.full_y0;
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
    std::vector<exr::ExrPart> parts;
    if (const std::optional<std::string> why = exr::read_exr_parts(path, parts)) {
        return file_error(path, *why);
    }
    if (parts.empty()) {
        return file_error(path, "holds no image");
    }
    for (const exr::ExrPart& part : parts) {
        if (part.deep) {
            return file_error(path,
                              "is a deep image; lpe reads flat layers (a path log holds "
                              "the deep data)");
        }
    }
    const exr::ExrPart& first = parts.front();
    const Window window = union_window(parts);
    // Parts far apart (or a damaged header) may span more than any frame: refuse it before
    // allocating (2^31 floats, as the reader refuses a part).
    if (double(window.width()) * double(window.height()) * 3.0 > double(std::size_t(1) << 31)) {
        return file_error(path, "the parts' data windows span " + std::to_string(window.width())
                                    + "x" + std::to_string(window.height())
                                    + " pixels, too large to read");
    }
    // The previews fill the display window: the same bound, so that a header claiming a huge
    // one is refused here rather than failing an allocation after the EXRs are written.
    if (double(first.full_width) * double(first.full_height) * 3.0 > double(std::size_t(1) << 31)) {
        return file_error(path, "claims a display window of " + std::to_string(first.full_width)
                                    + "x" + std::to_string(first.full_height)
                                    + " pixels, too large to show");
    }
    const int width = window.width(), height = window.height();
    LayersImage result;
    // By name: Frame's fields list the data window's origin between the display window's size
    // and origin.
    result.frame.full_width = first.full_width, result.frame.full_height = first.full_height;
    result.frame.full_x0 = first.full_x0, result.frame.full_y0 = first.full_y0;
    result.frame.x0 = window.x0, result.frame.y0 = window.y0;
    result.colour_space = tagged_colour_space(first);
    if (const auto samples = first.ints.find("lpe:samples"); samples != first.ints.end()) {
        result.samples = samples->second;
    }
    result.beauty = RgbImage(width, height);
    bool beauty_found[3] = {false, false, false};
    // Layers by name, in the order their first channel appears.
    std::vector<std::string> order;
    std::map<std::string, std::pair<ExrLayer, int>> found;  // layer, mask of components seen

    for (std::size_t index = 0; index < parts.size(); ++index) {
        const exr::ExrPart& part = parts[index];
        result.skipped.insert(result.skipped.end(), part.set_aside.begin(), part.set_aside.end());
        // A multi-part file may name a part and leave its channels bare (R G B).
        const std::string prefix = index > 0 ? part.name : "";
        const std::size_t nchannels = part.channels.size();
        for (std::size_t c = 0; c < nchannels; ++c) {
            std::string name = part.channels[c];
            if (!prefix.empty() && name.find('.') == std::string::npos) {
                name = prefix + "." + name;
            }
            const std::size_t dot = name.rfind('.');
            const std::string layer = dot == std::string::npos ? "" : name.substr(0, dot);
            const std::string suffix = dot == std::string::npos ? name : name.substr(dot + 1);
            const int k = component(suffix);
            const bool is_alpha = layer.empty() && (suffix == "A" || suffix == "a");
            if (is_alpha) {
                result.alpha.assign(std::size_t(width) * height, 0.0f);
                place_channel(part, c, window, result.alpha.data(), 1);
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
            place_channel(part, c, window, target->rgb.data() + k, 3);
        }
    }
    if (!(beauty_found[0] && beauty_found[1] && beauty_found[2])) {
        return file_error(path, "has no beauty: lpe needs the channels R, G and B");
    }
    // The writer's layer order when it recorded one, then whatever else the file holds.
    auto attribute = [&](const std::string& name) {
        const auto it = first.strings.find(name);
        return it == first.strings.end() ? std::string() : it->second;
    };
    std::vector<std::string> ordered;
    std::stringstream recorded(attribute("lpe:layers"));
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
        layer.expression = attribute("lpe:aov:" + name);
        layer.description = attribute("lpe:description:" + name);
        result.layers.push_back(std::move(layer));
    }
    return result;
}

RgbImage in_display_window(const RgbImage& image, const Frame& frame) {
    RgbImage shown(frame.full_width, frame.full_height);
    // The rows and columns both windows hold, in the display window's coordinates.
    const int x0 = std::max(frame.x0, frame.full_x0) - frame.full_x0;
    const int x1 =
        std::min(frame.x0 + image.width, frame.full_x0 + frame.full_width) - frame.full_x0;
    const int y0 = std::max(frame.y0, frame.full_y0) - frame.full_y0;
    const int y1 =
        std::min(frame.y0 + image.height, frame.full_y0 + frame.full_height) - frame.full_y0;
    for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
            const float* from =
                image.pixel(x + frame.full_x0 - frame.x0, y + frame.full_y0 - frame.y0);
            std::copy_n(from, 3, shown.pixel(x, y));
        }
    }
    return shown;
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
