#pragma once
// The machine a benchmark ran on, and the clocks and counters it reads.

#include <chrono>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

namespace odibr::bench {

struct MachineInfo {
    std::string cpu;
    int logical_cores = 0;
    int threads = 0;  // worker threads the renderers may use
    std::size_t memory_bytes = 0;
    std::string compiler;
    std::string build;  // "release" (NDEBUG) or "debug"
    std::string date_utc;
};
[[nodiscard]] MachineInfo machineInfo();
[[nodiscard]] nlohmann::json toJson(const MachineInfo& machine);
[[nodiscard]] std::string machineLine(const MachineInfo& machine);

// Peak resident set size of this process so far (getrusage).
[[nodiscard]] std::size_t peakRssBytes();
// CPU seconds (user and system, every thread) this process has used so far; on a shared
// machine CPU time per unit of work varies far less than wall-clock time.
[[nodiscard]] double cpuSeconds();

class Stopwatch {
  public:
    Stopwatch() : m_start(std::chrono::steady_clock::now()) {}
    [[nodiscard]] double seconds() const {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
    }

  private:
    std::chrono::steady_clock::time_point m_start;
};

}  // namespace odibr::bench
