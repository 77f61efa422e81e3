#pragma once
// Parsing of option values shared by several subcommands.

#include <tbb/global_control.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "odibr/inpaint.h"
#include "odibr/input_faults.h"
#include "odibr/render.h"
#include "odibr/rig.h"

namespace odibr::cli {

// "a,b,c" → {"a", "b", "c"} (empty items dropped); empty text → {}.
[[nodiscard]] std::vector<std::string> splitList(const std::string& text, char separator = ',');

// The whole of `text` as a finite number > 0; nothing when it is anything else.
[[nodiscard]] std::optional<double> positiveNumber(const std::string& text);

// The frames a light field holds: its video files' own count (from the first camera's colour
// file), else Frames_number.
[[nodiscard]] std::size_t framesOfLightField(const std::filesystem::path& dir_or_file);
// --frames START:COUNT (COUNT >= 1, START + COUNT <= available); "" is every frame.
[[nodiscard]] FrameRange parseFrameRange(const std::string& text, std::size_t available);

// "auto" → 0 (meaning: choose), else a positive number of metres.
[[nodiscard]] double parseRadius(const std::string& text);

// Camera settings from --projection, --res (N or WxH) and --fov.
[[nodiscard]] CameraSettings cameraSettingsOf(const std::string& projection,
                                              const std::string& resolution, double fov_deg);

// Option values named by the library's enumerations; a bad one is an odibr::Error naming the
// flag.
[[nodiscard]] Method parseMethod(const std::string& text);      // --method ray | warp
[[nodiscard]] Falloff parseFalloff(const std::string& text);    // --falloff gaussian | linear
[[nodiscard]] Rounding parseRounding(const std::string& text);  // --rounding hybrid | ...
[[nodiscard]] Inpaint parseInpaint(const std::string& text);    // --inpaint none | depth
// --view-dependent auto | on | off
[[nodiscard]] ViewDependent parseViewDependent(const std::string& text);
[[nodiscard]] DepthRepair parseDepthRepair(const std::string& text);  // --depth-repair

// The options that put faults into the inputs a command writes (input_faults.h): --depth-blur,
// --depth-noise, --depth-levels, --depth-shift-every, --color-noise, --fault-seed.
void addInputFaultOptions(CLI::App& sub, InputFaults& faults);

// A --max-memory value: "512M", "8G", "1.5G" (binary units) or plain bytes; "" is 0 (the
// default budget).
[[nodiscard]] std::size_t parseMemorySize(const std::string& text);

// The command-line flag of a library option field ("zband" → "--zband"), for error messages;
// the field itself when no flag sets it.
[[nodiscard]] std::string flagOf(const std::string& field);

// --threads N: a limit on TBB's workers while the returned object lives; 0 = all cores (no
// limit, null); negative values are refused.
[[nodiscard]] std::unique_ptr<tbb::global_control> limitThreads(int threads);

}  // namespace odibr::cli
