#pragma once
// The progress line of an extension job on stderr: views done, views per minute and the time
// left. On a terminal it updates in place; in a log (a batch job's output) it prints a line
// at most every ten seconds.

#include <chrono>
#include <cstddef>

namespace odibr {

class Progress {
  public:
    // `total` views in this share, `done` of them finished before this run.
    Progress(std::size_t total, std::size_t done, bool enabled);
    void viewDone();
    void finish();

  private:
    void print(bool force);

    std::size_t m_total, m_done, m_rendered = 0;
    bool m_enabled, m_terminal;
    std::chrono::steady_clock::time_point m_start, m_last_print;
};

}  // namespace odibr
