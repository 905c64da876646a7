// The progress bar of lpe-render.
#include "progress_bar.h"

#include "report.h"

#include <unistd.h>

#include <cstdio>
#include <string>

namespace lpe::app {

ProgressBar::ProgressBar(bool quiet)
    : m_quiet(quiet),
      m_tty(isatty(fileno(stderr)) != 0),
      m_start(Clock::now()),
      m_last_draw(m_start) {}

void ProgressBar::update(std::int64_t done, std::int64_t total) {
    if (m_quiet || total <= 0) {
        return;
    }
    std::lock_guard<std::mutex> lock(m_mutex);
    const auto now = Clock::now();
    const double elapsed = std::chrono::duration<double>(now - m_start).count();
    const double fraction = double(done) / double(total);
    const double rate = elapsed > 0 ? double(done) / elapsed : 0;
    const double eta = rate > 0 ? double(total - done) / rate : 0;
    if (m_tty) {
        if (now - m_last_draw < std::chrono::milliseconds(100) && done < total) {
            return;
        }
        m_last_draw = now;
        constexpr int kWidth = 30;
        const int filled = int(fraction * kWidth);
        std::string bar(std::size_t(filled), '=');
        bar += std::string(std::size_t(kWidth - filled), ' ');
        std::fprintf(stderr, "\r[%s] %5.1f%%  %.2f Msamples/s  elapsed %s  ETA %s   ", bar.c_str(),
                     100 * fraction, rate / 1e6, duration_text(elapsed).c_str(),
                     duration_text(eta).c_str());
        std::fflush(stderr);
    } else {
        const int decile = int(fraction * 10);
        if (decile > m_last_decile) {
            m_last_decile = decile;
            std::fprintf(stderr, "lpe-render: %3d%%  %.2f Msamples/s  elapsed %s\n", decile * 10,
                         rate / 1e6, duration_text(elapsed).c_str());
        }
    }
}

void ProgressBar::finish(std::int64_t samples, std::uint64_t rays) {
    if (m_quiet) {
        return;
    }
    const double elapsed = std::chrono::duration<double>(Clock::now() - m_start).count();
    if (m_tty) {
        std::fprintf(stderr, "\n");
    }
    const double mega = elapsed > 0 ? 1e-6 / elapsed : 0.0;
    std::fprintf(stderr,
                 "lpe-render: %lld samples, %llu rays in %s (%.2f Msamples/s, %.2f Mrays/s)\n",
                 static_cast<long long>(samples), static_cast<unsigned long long>(rays),
                 duration_text(elapsed).c_str(), double(samples) * mega, double(rays) * mega);
}

}  // namespace lpe::app
