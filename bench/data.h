#pragma once
// Where the benchmarks' data comes from: light fields found on disk or synthesized in memory,
// and the subsets of inputs and views a run uses.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "odibr/lightfield.h"
#include "odibr/synth.h"

namespace odibr::bench {

// The light field named by the environment variable `env` when it is set, else the first of
// `candidates` that holds a cameras.json; relative paths are tried from the working directory
// and then from the source tree. Throws odibr::Error when none exists.
[[nodiscard]] std::filesystem::path findLightField(const char* env,
                                                   const std::vector<std::string>& candidates);
// DIR/gt when it holds a cameras.json; nothing otherwise.
[[nodiscard]] std::optional<std::filesystem::path> gtFolderOf(const std::filesystem::path& dir);

// A light field rendered in memory by the synthetic truth source. Colour goes through 8-bit
// sRGB as in a light field written to disk; depth stays exact float.
[[nodiscard]] LightField synthesizeLightField(const SynthScene& scene,
                                              const std::vector<Camera>& cameras, int samples,
                                              const std::string& content_name);
// Bytes of colour and depth pixels a light field holds.
[[nodiscard]] std::size_t lightFieldBytes(const LightField& light_field);
// The `count` inputs whose viewing axes lie closest to the view's (ties: nearest centre), as a
// light field of copies; all of them when count is 0 or not smaller than the rig.
[[nodiscard]] LightField nearestInputs(const LightField& light_field, const Camera& view,
                                       std::size_t count);
// Views of a set whose centre lies within 1 mm of the rig centre.
[[nodiscard]] std::vector<std::size_t> centreViewIndices(const std::vector<Camera>& views,
                                                         const Vec3d& rig_centre);

}  // namespace odibr::bench
