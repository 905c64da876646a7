// Writing one scanline OpenEXR file of float or half channels, the way every lpe EXR is written:
// zip compression (zlib level 4), Rec.709 primaries and D65 white in `chromaticities`, no
// capture date (the same pixels give the same bytes), to a temporary file renamed into place.
#pragma once

#include "lpe/progress.h"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace lpe::exr {

struct ExrImage {
    int full_x0 = 0, full_y0 = 0;         ///< the display window's top-left corner
    int full_width = 0, full_height = 0;  ///< the display window's size
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;   ///< the data window [x0, x1) x [y0, y1)
    std::vector<std::string> channels;    ///< names, in the order of `pixels`
    /// The data window's rows, top to bottom, channels.size() values a pixel.
    std::vector<float> pixels;
    bool half = false;  ///< half channels, values clamped to +-65504 (the largest half)
    std::vector<std::pair<std::string, std::string>> strings;  ///< attributes, names as given
    std::vector<std::pair<std::string, int>> ints;
    int threads = 0;  ///< threads compressing (0 = all cores; the process's first call sets it)
};

/// Sizes OpenEXR's process-wide thread pool (0 = all cores) on the first call; later calls do
/// nothing. The writer and the reader call it; results do not depend on the count.
void set_exr_threads(int threads);

/// Writes `image` to `path` (to a temporary file beside it, then renamed, so that a failure
/// leaves no partial file and an earlier output intact). `progress` counts the rows written.
/// Returns why it failed, or nothing.
std::optional<std::string> write_exr_image(const std::string& path,
                                           const ExrImage& image,
                                           const ProgressFn& progress = {});

}  // namespace lpe::exr
