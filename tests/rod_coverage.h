#pragma once
// How much of each thin rod an image of a synthetic view shows. With flat shading (ambient 1:
// shade = albedo) and a rod of one colour R, a pixel of colour I whose background without the
// rods is B is covered by the rod to
//   alpha = clamp(dot(I − B, R − B) / |R − B|², 0, 1),
// and a rod's coverage is the sum of alpha over its pixels: its area in pixels.

#include <cstddef>
#include <string>
#include <vector>

#include "odibr/camera.h"
#include "odibr/image.h"
#include "odibr/synth.h"

namespace odibr::test {

struct RodCoverage {
    std::string name;
    std::size_t pixels = 0;  // in the rod's mask
    int length_px = 0;       // image rows or columns (the more) that the rod is seen in
    double truth = 0;        // coverage in the truth image
    double rendered = 0;     // coverage in the rendered image

    // The rod's mean width across its length in the truth.
    [[nodiscard]] double widthPx() const { return length_px > 0 ? truth / length_px : 0.0; }
};

// Per rod of `scene` (its objects named with `prefix`, each of a constant texture) that `view`
// sees: its mask is every pixel within 1 px of one where some ray of a 4 × 4 grid over the
// pixel first meets the rod, less those within 1 px of another rod (where the colours of two
// rods mix); B is the scene without the rods, rendered with `samples` as the truth was.
// Colours are linear RGB.
std::vector<RodCoverage> rodCoverage(const SynthScene& scene, const Camera& view, int samples,
                                     const Image& truth_color, const Image& rendered_color,
                                     const std::string& prefix = "rod ");

}  // namespace odibr::test
