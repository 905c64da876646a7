// lpe-comp's progress lines.
#include "progress_line.h"

#include "report.h"

#include <unistd.h>

#include <cstdio>

namespace lpe::app {

namespace {

constexpr auto kQuietStart = std::chrono::milliseconds(500);
constexpr auto kRedraw = std::chrono::milliseconds(100);

}  // namespace

bool parse_progress_mode(const std::string& text, ProgressMode& mode) {
    if (text == "auto") {
        mode = ProgressMode::Automatic;
    } else if (text == "always") {
        mode = ProgressMode::Always;
    } else if (text == "never") {
        mode = ProgressMode::Never;
    } else {
        return false;
    }
    return true;
}

std::string progress_text(const std::string& what,
                          std::uint64_t done,
                          std::uint64_t total,
                          double elapsed_seconds,
                          bool bar) {
    const double fraction = total > 0 ? double(std::min(done, total)) / double(total) : 1.0;
    std::string text = what + "  ";
    if (bar) {
        constexpr int kWidth = 20;
        const int filled = int(fraction * kWidth);
        text += "[" + std::string(std::size_t(filled), '=')
                + std::string(std::size_t(kWidth - filled), ' ') + "]  ";
    }
    char percent[16];
    std::snprintf(percent, sizeof percent, "%3d%%", int(fraction * 100));
    text += percent;
    text += "  elapsed " + duration_text(elapsed_seconds);
    // No ETA from the first few per cent: a step's set-up (allocating and zeroing its images)
    // comes before its first unit of work, and an estimate from it alone is many times too high.
    if (fraction >= 0.05 && fraction < 1) {
        text += "  ETA " + duration_text(elapsed_seconds * (1 - fraction) / fraction);
    }
    return text;
}

ProgressLine::ProgressLine(std::string what, ProgressMode mode)
    : m_what(std::move(what)),
      m_tty(isatty(fileno(stderr)) != 0),
      m_start(Clock::now()),
      m_last_draw(m_start) {
    m_enabled = mode == ProgressMode::Always || (mode == ProgressMode::Automatic && m_tty);
}

ProgressLine::~ProgressLine() {
    if (!m_enabled) {
        return;
    }
    const std::lock_guard<std::mutex> lock(m_mutex);
    if (m_tty && m_drawn) {
        // Overwrite the bar with the step's total (ESC [K clears what the bar left to its
        // right); a step that failed never reached its total, and its bar is only cleared, so
        // that the error printed next starts on a clean line.
        if (m_total > 0 && m_done >= m_total) {
            const double elapsed = std::chrono::duration<double>(Clock::now() - m_start).count();
            std::fprintf(stderr, "\r%s: %s done in %s\x1b[K\n", program_name().c_str(),
                         m_what.c_str(), duration_text(elapsed).c_str());
        } else {
            std::fprintf(stderr, "\r\x1b[K");
        }
    }
}

ProgressFn ProgressLine::callback() {
    if (!m_enabled) {
        return {};
    }
    return [this](std::uint64_t done, std::uint64_t total) { update(done, total); };
}

void ProgressLine::update(std::uint64_t done, std::uint64_t total) {
    const std::lock_guard<std::mutex> lock(m_mutex);
    if (total != m_total) {
        m_total = total;
        m_done = 0;
    }
    m_done = std::max(m_done, done);
    const auto now = Clock::now();
    const double elapsed = std::chrono::duration<double>(now - m_start).count();
    if (m_tty) {
        const bool finished = m_done >= m_total;
        if (now - m_start < kQuietStart || (now - m_last_draw < kRedraw && !finished)) {
            return;
        }
        m_last_draw = now;
        m_drawn = true;
        std::fprintf(stderr, "\r%s: %s\x1b[K", program_name().c_str(),
                     progress_text(m_what, m_done, m_total, elapsed, true).c_str());
        std::fflush(stderr);
        return;
    }
    const int tenth = m_total > 0 ? int(10 * std::min(m_done, m_total) / m_total) : 10;
    if (tenth > m_last_tenth) {
        m_last_tenth = tenth;
        std::fprintf(stderr, "%s: %s\n", program_name().c_str(),
                     progress_text(m_what, m_done, m_total, elapsed, false).c_str());
    }
}

Expected<PathLog> read_path_log_shown(const std::string& path, ProgressMode mode) {
    ProgressLine line("reading " + path, mode);
    return read_path_log(path, 0, line.callback());
}

std::vector<LogAov> evaluate_log_shown(const PathLog& log,
                                       const std::vector<const CompiledExpression*>& expressions,
                                       ProgressMode mode) {
    const KeyVerdicts verdicts = [&] {
        ProgressLine line("certifying " + std::to_string(log.keys.size()) + " keys", mode);
        return KeyVerdicts(log, expressions, 0, line.callback());
    }();
    ProgressLine line("evaluating " + std::to_string(expressions.size()) + " layers", mode);
    return evaluate_log(log, verdicts, 0, line.callback());
}

}  // namespace lpe::app
