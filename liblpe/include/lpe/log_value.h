// One entry's value in a path log.
#pragma once

namespace lpe {

/// Scene-linear RGB, as the renderer sums it.
struct LogValue {
    float r = 0, g = 0, b = 0;
};

/// Rec.709 luminance: the weights every energy total and fraction of a log uses.
inline double luminance(const LogValue& v) {
    return 0.2126 * v.r + 0.7152 * v.g + 0.0722 * v.b;
}

}  // namespace lpe
