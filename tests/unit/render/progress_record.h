// A ProgressFn for tests that keeps every report it hears, from any thread, in arrival order.
#pragma once

#include "lpe/progress.h"

#include <cstdint>
#include <mutex>
#include <utility>
#include <vector>

namespace lpe::render::testing {

struct ProgressRecord {
    std::mutex mutex;
    std::vector<std::pair<std::uint64_t, std::uint64_t>> calls;  ///< (done, total) each
    ProgressFn watcher() {
        return [this](std::uint64_t done, std::uint64_t total) {
            const std::lock_guard<std::mutex> lock(mutex);
            calls.emplace_back(done, total);
        };
    }
};

}  // namespace lpe::render::testing
