#pragma once
// Hole filling of a rendered view from the background side. Holes of a depth-image-based
// render are mostly disocclusions: surfaces behind a foreground edge that no input camera saw.
// Their true content continues the background beside them, never the foreground, so the fill
// is a push-pull that prefers the farther depth wherever it averages: coarser levels average
// only the samples within a depth tolerance of the farthest, and each hole pixel is pulled
// from the farthest of its coarser neighbours.

#include <cstddef>
#include <optional>
#include <string>

#include "odibr/blend.h"
#include "odibr/film.h"

namespace odibr {

enum class Inpaint { None, Depth };

[[nodiscard]] std::optional<Inpaint> inpaintFromName(const std::string& name);  // "none" | "depth"
[[nodiscard]] const char* inpaintName(Inpaint inpaint);

struct InpaintSettings {
    // Samples whose depth lies within this fraction of the farthest one count as background.
    float depth_tolerance = kSameSurfaceThreshold;
};

// Fills colour and depth of every hole pixel (film.holes) from the non-hole pixels; the hole
// mask and the weights are left as they are, so the mask still tells which pixels were filled.
// Returns the number of pixels filled (0 when the film has no non-hole pixel to fill from).
std::size_t fillHoles(Film& film, const InpaintSettings& settings = {});

}  // namespace odibr
