// Progress of long library work (reading a path log, evaluating it), for front ends that show
// it. The library only counts; what to draw, and whether, is the front end's business.
#pragma once

#include <cstdint>
#include <functional>

namespace lpe {

/// Called with the units of work done so far and their total. It may be called from any of
/// the worker threads, so it must be thread-safe. `done` grows with the work, but calls from
/// different threads may arrive out of order (show the largest seen); the last call has
/// done == total. An empty function: nobody is watching.
using ProgressFn = std::function<void(std::uint64_t done, std::uint64_t total)>;

}  // namespace lpe
