// Multi-layer EXRs the way Nuke reads them: the beauty as R G B A, each layer as NAME.R NAME.G
// NAME.B, each layer's expression in the header as lpe:aov:NAME. Written by eval and run;
// read back, or read from another renderer (V-Ray, Arnold, Karma), for grading and checks.
//
// Conventions for comp: images cover a window of the frame in row order and hold means per
// pixel in the file's colour space (scene-linear Rec.709 for what lpe writes).
#pragma once

#include "comp/image.h"
#include "lpe/diagnostic.h"
#include "lpe/path_log.h"
#include "lpe/progress.h"

#include <string>
#include <vector>

namespace lpe::comp {

/// Where a window of pixels sits in its frame, in the EXR's pixel coordinates: the frame is the
/// display window, the window the data window. The window may stick out of the frame
/// (overscan) or cover part of it (a crop).
struct Frame {
    int full_width = 0, full_height = 0;  ///< the display window's size
    int x0 = 0, y0 = 0;                   ///< the data window's top-left corner
    int full_x0 = 0, full_y0 = 0;         ///< the display window's top-left corner
};

struct ExrLayer {
    std::string name;
    std::string expression;  ///< empty when the file does not say
    RgbImage image;
    std::string description = {};  ///< what the layer is, for people (lpe:description:NAME)
};

/// The contents of a layers EXR.
struct LayersImage {
    Frame frame;
    RgbImage beauty;
    std::vector<float> alpha;  ///< one per pixel; empty when the file has none
    std::vector<ExrLayer> layers;
    std::string colour_space;             ///< as the header tags it, empty when it does not
    int samples = 0;                      ///< lpe:samples, 0 when unknown
    std::vector<std::string> skipped;     ///< channels that are not part of an RGB layer
    std::vector<std::string> attributes;  ///< extra "name=value" string attributes to write

    const ExrLayer* find(const std::string& name) const;
};

/// Writes `image` (temporary file, then rename) through libexr: the same layers give the same
/// bytes, and half channels are clamped to +-65504, the largest half. `progress` counts the
/// rows written. Returns the errors, empty on success.
std::vector<Diagnostic> write_layers_exr(const std::string& path,
                                         const LayersImage& image,
                                         bool half,
                                         const ProgressFn& progress = {});

/// Reads any multi-layer EXR: the beauty from R G B (A), a layer from every NAME.R NAME.G NAME.B
/// triple (also .r/.red and multi-part files whose parts are named), expressions from lpe:aov:*.
/// The frame is the file's display and data windows. Parts with data windows of their own (as
/// Arnold's autocrop writes them) are placed in the union of the windows, zero outside their
/// own. Channels that are not colour (uint ids, subsampled, lone ones) are listed in `skipped`.
Expected<LayersImage> read_layers_exr(const std::string& path);

/// `image` (the data window's pixels) as the frame shows it: the display window, black where the
/// data window has no pixels (a crop), without what lies outside (overscan). Nuke's viewer and
/// the previews of an EXR input show this.
RgbImage in_display_window(const RgbImage& image, const Frame& frame);

/// A log's window as a Frame, and a log image (sums over the samples) as means per pixel.
Frame log_frame(const PathLogInfo& info);
RgbImage log_image(const PathLogInfo& info, const std::vector<LogValue>& sums);

}  // namespace lpe::comp
