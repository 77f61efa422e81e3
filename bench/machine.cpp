#include "machine.h"

#include <sys/resource.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <thread>

namespace odibr::bench {

MachineInfo machineInfo() {
    MachineInfo m;
    std::ifstream cpuinfo("/proc/cpuinfo");
    for (std::string line; std::getline(cpuinfo, line);) {
        if (line.rfind("model name", 0) == 0) {
            const auto colon = line.find(':');
            m.cpu = colon == std::string::npos ? line : line.substr(colon + 2);
            break;
        }
    }
    m.logical_cores = int(std::thread::hardware_concurrency());
    m.threads = int(std::min<std::size_t>(
        std::size_t(tbb::this_task_arena::max_concurrency()),
        tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
    const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
    m.memory_bytes = pages > 0 && page > 0 ? std::size_t(pages) * std::size_t(page) : 0;
#if defined(__clang__)
    m.compiler = "clang " __clang_version__;
#elif defined(__GNUC__)
    m.compiler = "gcc " __VERSION__;
#else
    m.compiler = "unknown";
#endif
#ifdef NDEBUG
    m.build = "release";
#else
    m.build = "debug";
#endif
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    char date[32];
    std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", &utc);
    m.date_utc = date;
    return m;
}

nlohmann::json toJson(const MachineInfo& m) {
    return {{"cpu", m.cpu},           {"logical_cores", m.logical_cores},
            {"threads", m.threads},   {"memory_bytes", m.memory_bytes},
            {"compiler", m.compiler}, {"build", m.build},
            {"date_utc", m.date_utc}};
}

std::string machineLine(const MachineInfo& m) {
    char text[512];
    std::snprintf(text, sizeof text, "%s, %d logical cores (%d threads used), %.1f GiB RAM, %s, %s",
                  m.cpu.c_str(), m.logical_cores, m.threads, double(m.memory_bytes) / (1 << 30),
                  m.compiler.c_str(), m.date_utc.c_str());
    return text;
}

std::size_t peakRssBytes() {
    rusage usage{};
    if (::getrusage(RUSAGE_SELF, &usage) != 0) return 0;
    return std::size_t(usage.ru_maxrss) * 1024;  // kilobytes on Linux
}

double cpuSeconds() {
    rusage usage{};
    if (::getrusage(RUSAGE_SELF, &usage) != 0) return 0;
    const auto seconds = [](const timeval& t) { return double(t.tv_sec) + 1e-6 * t.tv_usec; };
    return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

}  // namespace odibr::bench
