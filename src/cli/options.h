#pragma once
// Parsing of option values shared by several subcommands.

#include <tbb/global_control.h>

#include <memory>
#include <string>
#include <vector>

#include "odibr/rig.h"

namespace odibr::cli {

// "a,b,c" → {"a", "b", "c"}; empty text → {}.
[[nodiscard]] std::vector<std::string> splitList(const std::string& text);

// "auto" → 0 (meaning: choose), else a positive number of metres.
[[nodiscard]] double parseRadius(const std::string& text);

// Camera settings from --projection, --res (N or WxH) and --fov.
[[nodiscard]] CameraSettings cameraSettingsOf(const std::string& projection,
                                              const std::string& resolution, double fov_deg);

// --threads N: a limit on TBB's workers while the returned object lives; 0 = all cores (no
// limit, null); negative values are refused.
[[nodiscard]] std::unique_ptr<tbb::global_control> limitThreads(int threads);

}  // namespace odibr::cli
