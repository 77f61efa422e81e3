#pragma once
// From a sweep's per-pixel evidence to one camera's flag and parallax depth: seeds (pixels
// whose own depth is clearly not photo-consistent while a farther one is) lose their local
// outliers and specks, grow a little along their surface into pixels that are not clearly
// Lambertian, and take a median-filtered parallax depth never in front of the recorded
// surface; last, the flag's border is pulled in, since a frame pixel flagged by mistake leaks
// its colour into the reflection while a missed mirror pixel only renders as it did before.

#include "odibr/view_dependent.h"
#include "view_dependent/photo_consistency.h"

namespace odibr::vd {

[[nodiscard]] ParallaxLayer flagRegion(const SweepEvidence& evidence, const Image& depth,
                                       const AnalysisSettings& settings);

}  // namespace odibr::vd
