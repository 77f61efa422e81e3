#pragma once
// The disk pattern of a view: which input camera's disk window dominates each pixel's ray.
// A diagnostic of the blending (dissertation §4.6, Figure 4.6): the pattern shows the disks a
// radius gives, where windows overlap and where no window is crossed (the holes it causes).

#include <vector>

#include "odibr/disk_window.h"
#include "odibr/image.h"

namespace odibr {

// Per pixel (row-major), the index of the input whose window weighs the most along the ray
// through the pixel's centre (the lowest index among equals), or -1 where every weight is 0.
[[nodiscard]] std::vector<int> dominantCameras(const Camera& view,
                                               const std::vector<Camera>& inputs,
                                               const DiskWindow& window);

// A distinct, bright display colour per camera index (sRGB-encoded, in [0, 1]).
[[nodiscard]] Vec3f patternColour(int camera);

// The pattern as an sRGB-encoded RGB image: patternColour of the dominant camera, black where
// there is none.
[[nodiscard]] Image diskPattern(const Camera& view, const std::vector<Camera>& inputs,
                                const DiskWindow& window);

}  // namespace odibr
