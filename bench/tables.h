#pragma once
// Small writers of the benchmarks' tables: numbers as cells, markdown, CSV and JSON, files.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace odibr::bench {

// A number as table text: fixed precision, "-" for NaN.
[[nodiscard]] std::string fixed(double value, int precision);
// A number as JSON: null where it is not finite.
[[nodiscard]] nlohmann::json jsonNumber(double value);
// Markdown table from a header and rows of cells.
[[nodiscard]] std::string markdownTable(const std::vector<std::string>& header,
                                        const std::vector<std::vector<std::string>>& rows);
// CSV from the same (cells with commas or quotes are quoted).
[[nodiscard]] std::string csvTable(const std::vector<std::string>& header,
                                   const std::vector<std::vector<std::string>>& rows);
void writeText(const std::filesystem::path& file, const std::string& text);

}  // namespace odibr::bench
