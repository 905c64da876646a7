// One entry's value in a path log.
#pragma once

namespace lpe {

/// Scene-linear RGB, as the renderer sums it.
struct LogValue {
    float r = 0, g = 0, b = 0;
};

}  // namespace lpe
