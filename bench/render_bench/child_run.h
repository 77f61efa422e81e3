#pragma once
// Settings run each in a process of its own (this program's `run`), so that each peak RSS is
// its own.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "source.h"

namespace odibr::bench {

struct ChildRun {
    SourceArgs source;
    std::string setting, max_memory;  // max_memory empty: the renderer's default budget
    int repeats = 3;
};

// Runs each in turn with `threads` worker threads and returns the JSON each wrote; the files
// go to OUT/.runs, removed afterwards. Throws std::runtime_error when a run fails.
[[nodiscard]] std::vector<nlohmann::json> runInChildren(const std::vector<ChildRun>& runs,
                                                        int threads,
                                                        const std::filesystem::path& out);

}  // namespace odibr::bench
