#pragma once
// The report of table and scale: one row per setting's run (as `run` writes it in JSON), the
// ray against warp ratios, as markdown, CSV and JSON.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace odibr::bench {

constexpr double kMiB = 1024.0 * 1024.0;

// A number of a run's JSON, NaN when absent; the mean of a figure's {mean, std, count}.
[[nodiscard]] double num(const nlohmann::json& j, const char* key);
[[nodiscard]] double mean(const nlohmann::json& j, const char* key);

struct Report {
    std::string markdown, csv;
    nlohmann::json data;
};

// `context` lines go under the title.
[[nodiscard]] Report reportTable(const std::vector<nlohmann::json>& runs, const std::string& title,
                                 const std::vector<std::string>& context);

// DIR/STEM.md, .csv and .json (the report's data with `extra`), and the markdown on stdout.
void writeReport(const std::filesystem::path& dir, const std::string& stem, const Report& report,
                 const nlohmann::json& extra);

}  // namespace odibr::bench
