#pragma once
// The progress line of a job (an extension, a render in parts) on stderr: items done, items
// per minute and the time left. On a terminal it updates in place; in a log (a batch job's output)
// it prints a line at most every ten seconds.

#include <chrono>
#include <cstddef>

namespace odibr {

class Progress {
  public:
    // "`job`: 3/10 `items`, …": `total` items in this share, `done` of them finished before
    // this run.
    Progress(const char* job, const char* items, std::size_t total, std::size_t done, bool enabled);
    void itemDone();
    void finish();

  private:
    void print(bool force);

    const char* m_job;
    const char* m_items;
    std::size_t m_total, m_done, m_rendered = 0;
    bool m_enabled, m_terminal;
    std::chrono::steady_clock::time_point m_start, m_last_print;
};

}  // namespace odibr
