// Writing a rendered frame as one multi-layer OpenEXR file, Nuke-style: the beauty as R G B A,
// each AOV as NAME.R NAME.G NAME.B, scene-linear Rec.709, settings and expressions in the header.
#pragma once

#include "lpe/diagnostic.h"
#include "render/renderer.h"

#include <string>
#include <vector>

namespace lpe::render {

struct ExrOptions {
    bool half = false;      ///< half-float channels, clamped to +-65504 (the largest half)
    bool variance = false;  ///< add variance.R/G/B: the variance of each pixel's mean
    bool data = false;      ///< add depth.Z, N.X/Y/Z and albedo.R/G/B of the camera rays' hits
    int threads = 0;  ///< threads compressing the file (0 = all cores; the first call sets it)
    /// Extra string attributes, stored under these names as they are (EXR names: "Software").
    std::vector<std::pair<std::string, std::string>> attributes;
};

/// Writes to a temporary file beside `path` and renames it, so a failure leaves no partial file
/// and an earlier output intact. Returns the errors (empty on success).
std::vector<Diagnostic> write_exr(const RenderedFrame& frame,
                                  const std::string& path,
                                  const ExrOptions& options);

}  // namespace lpe::render
