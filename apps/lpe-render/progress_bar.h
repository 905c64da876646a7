// Progress on the terminal for long renders: a rate-limited bar on a TTY (samples/s, elapsed,
// ETA), a plain line every 10 % otherwise, nothing when quiet.
#pragma once

#include <chrono>
#include <cstdint>
#include <mutex>

namespace lpe::app {

class ProgressBar {
public:
    explicit ProgressBar(bool quiet);
    /// Called from render threads with pixel-samples done and the total.
    void update(std::int64_t done, std::int64_t total);
    /// Ends the bar's line and prints the totals.
    void finish(std::int64_t samples, std::uint64_t rays);

private:
    using Clock = std::chrono::steady_clock;
    bool m_quiet;
    bool m_tty;
    Clock::time_point m_start;
    Clock::time_point m_last_draw;
    int m_last_decile = -1;
    std::mutex m_mutex;
};

}  // namespace lpe::app
