// Progress of lpe-comp's long steps (reading a log, evaluating it, writing an EXR). On a
// terminal, a line that appears once a step has taken half a second, so that quick runs stay
// quiet, redrawn at most ten times a second and finished with the step's time. Off a terminal
// nothing, unless asked for (`--progress always`, for render-farm logs): then a plain line per
// tenth of the step.
#pragma once

#include "lpe/path_log.h"
#include "lpe/progress.h"

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace lpe::app {

enum class ProgressMode { Automatic, Always, Never };

/// Parses "auto", "always" or "never" (the --progress flag's values).
bool parse_progress_mode(const std::string& text, ProgressMode& mode);

/// What one progress line says: "reading shot.lpl  [=====     ]  52%  elapsed 1.2s  ETA 1.1s"
/// (the bar only on a terminal).
std::string progress_text(const std::string& what,
                          std::uint64_t done,
                          std::uint64_t total,
                          double elapsed_seconds,
                          bool bar);

/// One step's progress, shown on stderr from the step's start to the object's end.
class ProgressLine {
public:
    ProgressLine(std::string what, ProgressMode mode);
    ~ProgressLine();
    ProgressLine(const ProgressLine&) = delete;
    ProgressLine& operator=(const ProgressLine&) = delete;

    /// A function for the library to call, from any thread; valid while this object lives.
    ProgressFn callback();

private:
    using Clock = std::chrono::steady_clock;
    void update(std::uint64_t done, std::uint64_t total);

    std::string m_what;
    bool m_enabled;
    bool m_tty;
    Clock::time_point m_start;
    Clock::time_point m_last_draw;
    std::uint64_t m_done = 0;  ///< the largest count heard (calls may arrive out of order)
    std::uint64_t m_total = 0;
    bool m_drawn = false;
    int m_last_tenth = -1;
    std::mutex m_mutex;
};

/// read_path_log with a progress line, "reading PATH": every subcommand that reads a log.
Expected<PathLog> read_path_log_shown(const std::string& path, ProgressMode mode);

/// evaluate_log with progress lines: "certifying N keys", then "evaluating M layers" (the first
/// can take as long as the second on a log with many keys, and would leave the second's first
/// ETA far too high if it were not counted).
std::vector<LogAov> evaluate_log_shown(const PathLog& log,
                                       const std::vector<const CompiledExpression*>& expressions,
                                       ProgressMode mode);

}  // namespace lpe::app
