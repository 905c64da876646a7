// Counting work towards a total for a ProgressFn, from any thread.
#pragma once

#include "lpe/progress.h"

#include <algorithm>
#include <atomic>
#include <cstdint>

namespace lpe {

class ProgressCounter {
public:
    ProgressCounter(const ProgressFn& report, std::uint64_t total)
        : m_report(report), m_total(total) {}

    /// Sets the total before any work is counted (when it is known only once work has begun).
    void set_total(std::uint64_t total) { m_total = total; }
    /// Adds units done and reports the new count (never past the total).
    void add(std::uint64_t units) {
        if (m_report) {
            const std::uint64_t done = m_done.fetch_add(units, std::memory_order_relaxed) + units;
            m_report(std::min(done, m_total), m_total);
        }
    }
    /// Reports the work as complete, whatever was counted.
    void finish() {
        if (m_report) {
            m_report(m_total, m_total);
        }
    }

private:
    const ProgressFn& m_report;
    std::uint64_t m_total;
    std::atomic<std::uint64_t> m_done{0};
};

}  // namespace lpe
