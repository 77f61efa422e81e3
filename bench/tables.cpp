#include "tables.h"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "odibr/error.h"

namespace odibr::bench {

namespace fs = std::filesystem;

std::string fixed(double value, int precision) {
    if (!std::isfinite(value)) return "-";
    char text[64];
    std::snprintf(text, sizeof text, "%.*f", precision, value);
    return text;
}

nlohmann::json jsonNumber(double value) {
    return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json();
}

std::string markdownTable(const std::vector<std::string>& header,
                          const std::vector<std::vector<std::string>>& rows) {
    std::string out = "|";
    for (const std::string& h : header) out += " " + h + " |";
    out += "\n|";
    for (std::size_t k = 0; k < header.size(); ++k) out += k == 0 ? " --- |" : " ---: |";
    out += "\n";
    for (const auto& row : rows) {
        out += "|";
        for (const std::string& cell : row) out += " " + cell + " |";
        out += "\n";
    }
    return out;
}

std::string csvTable(const std::vector<std::string>& header,
                     const std::vector<std::vector<std::string>>& rows) {
    const auto cell = [](const std::string& text) {
        if (text.find_first_of(",\"\n") == std::string::npos) return text;
        std::string quoted = "\"";
        for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
        return quoted + "\"";
    };
    std::string out;
    for (std::size_t k = 0; k < header.size(); ++k) out += (k ? "," : "") + cell(header[k]);
    out += "\n";
    for (const auto& row : rows) {
        for (std::size_t k = 0; k < row.size(); ++k) out += (k ? "," : "") + cell(row[k]);
        out += "\n";
    }
    return out;
}

void writeText(const fs::path& file, const std::string& text) {
    if (file.has_parent_path()) fs::create_directories(file.parent_path());
    std::ofstream out(file, std::ios::binary);
    out << text;
    if (!out) throw Error(file.string(), "output", file.string(), "cannot be written");
}

}  // namespace odibr::bench
