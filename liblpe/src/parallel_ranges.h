// Running a loop body over ranges of an index on a bounded number of threads (oneTBB), with
// exceptions carried out of the loop.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstddef>
#include <exception>
#include <mutex>

namespace lpe {

// Runs body(begin, end) over ranges of [0, count) on up to `nthreads` threads. What the body
// throws (an allocation that failed) is rethrown here, once the loop is over: no exception
// crosses TBB.
template <typename Body>
void parallel_ranges(std::size_t count, std::size_t grain, int nthreads, const Body& body) {
    std::mutex mutex;
    std::exception_ptr failure;
    tbb::task_arena arena(nthreads > 0 ? nthreads : tbb::task_arena::automatic);
    arena.execute([&] {
        tbb::parallel_for(
            tbb::blocked_range<std::size_t>(0, count, std::max<std::size_t>(grain, 1)),
            [&](const tbb::blocked_range<std::size_t>& r) {
                try {
                    body(r.begin(), r.end());
                } catch (...) {
                    const std::lock_guard<std::mutex> lock(mutex);
                    if (!failure) {
                        failure = std::current_exception();
                    }
                }
            });
    });
    if (failure) {
        std::rethrow_exception(failure);
    }
}

}  // namespace lpe
