#include "progress.h"

#include <unistd.h>

#include <cstdio>
#include <string>

namespace odibr {

namespace {

constexpr double kLogInterval = 10.0;  // seconds between lines in a log

std::string durationText(double seconds) {
    const long s = long(seconds + 0.5);
    char text[32];
    if (s >= 3600) {
        std::snprintf(text, sizeof text, "%ldh%02ldm", s / 3600, s / 60 % 60);
    } else {
        std::snprintf(text, sizeof text, "%ldm%02lds", s / 60, s % 60);
    }
    return text;
}

}  // namespace

Progress::Progress(const char* job, const char* items, std::size_t total, std::size_t done,
                   bool enabled)
    : m_job(job),
      m_items(items),
      m_total(total),
      m_done(done),
      m_enabled(enabled),
      m_terminal(::isatty(STDERR_FILENO) != 0),
      m_start(std::chrono::steady_clock::now()),
      m_last_print(m_start) {
    print(true);
}

void Progress::itemDone() {
    ++m_done;
    ++m_rendered;
    print(false);
}

void Progress::finish() {
    print(true);
    if (m_enabled && m_terminal) std::fputc('\n', stderr);
}

void Progress::print(bool force) {
    if (!m_enabled) return;
    const auto now = std::chrono::steady_clock::now();
    const double since_print = std::chrono::duration<double>(now - m_last_print).count();
    if (!force && !m_terminal && since_print < kLogInterval) return;
    m_last_print = now;
    const double elapsed = std::chrono::duration<double>(now - m_start).count();
    std::string line = std::string(m_job) + ": " + std::to_string(m_done) + "/" +
                       std::to_string(m_total) + " " + m_items;
    if (m_rendered > 0 && elapsed > 0) {
        const double per_minute = 60.0 * double(m_rendered) / elapsed;
        char rate[32];
        std::snprintf(rate, sizeof rate, "%.1f", per_minute);
        line += ", " + std::string(rate) + " " + m_items + "/min, ETA " +
                durationText(double(m_total - m_done) * 60.0 / per_minute);
    }
    if (m_terminal) {
        std::fprintf(stderr, "\r%-72s", line.c_str());
    } else {
        std::fprintf(stderr, "%s\n", line.c_str());
    }
    std::fflush(stderr);
}

}  // namespace odibr
