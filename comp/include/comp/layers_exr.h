// Writing AOV layers evaluated from a path log as one multi-layer EXR, the way Nuke reads it:
// the beauty as R G B A, each layer as NAME.R NAME.G NAME.B, expressions in the header.
//
// Conventions for comp: images cover a window of the frame in row order, scene-linear Rec.709,
// values are means per pixel (sums divided by the sample count before writing).
#pragma once

#include "lpe/diagnostic.h"
#include "lpe/path_log.h"

#include <string>
#include <vector>

namespace lpe::comp {

struct Layer {
    std::string name;
    std::string expression;
    std::vector<LogValue> image;  ///< sums over the samples, window pixels
};

/// Writes beauty, alpha and layers of `info`'s window (temporary file, then rename). Returns the
/// errors, empty on success.
std::vector<Diagnostic> write_layers_exr(const std::string& path,
                                         const PathLogInfo& info,
                                         const std::vector<LogValue>& beauty,
                                         const std::vector<float>& alpha,
                                         const std::vector<Layer>& layers,
                                         bool half);

}  // namespace lpe::comp
