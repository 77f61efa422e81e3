#pragma once
// Parsing of option values shared by several subcommands.

#include <string>
#include <vector>

namespace odibr::cli {

// "a,b,c" → {"a", "b", "c"}; empty text → {}.
[[nodiscard]] std::vector<std::string> splitList(const std::string& text);

// "auto" → 0 (meaning: choose), else a positive number of metres.
[[nodiscard]] double parseRadius(const std::string& text);

}  // namespace odibr::cli
