#pragma once
// Conditioning of estimated input depth before it becomes surfels or splats. Estimated depth
// (a multi-view estimator, a sensor, a codec and upsampling) has soft edges: where a
// foreground stands before a background, the inverse depth is a ramp over a few pixels, and
// each in-between pixel, once unprojected, floats between the two surfaces — it hides the
// background in views that look past the edge and smears the foreground's silhouette. Exact
// depth (a renderer's) steps from one surface to the other between two pixels.
//
// Per input: a pixel is reliable along an axis when some 5-pixel run through it along that
// axis is linear in inverse depth (a plane is affine in inverse depth) within the camera's
// own noise, which the stage estimates; a pixel within a depth edge's zone that is unreliable
// along either axis lies on a ramp. Each ramp pixel takes the depth of the side its colour
// belongs to (the reliable pixels nearby of its colour), unless its neighbouring inputs agree
// with its colour clearly better at another depth of a sweep along its ray (a thin object the
// blur has swallowed whole has no reliable pixel of its colour). Under `Auto` a camera is
// repaired only where its depth steps are mostly spread over several pixels; exact depth steps
// between two. docs/depth-repair.md has the method and its measured effect.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "odibr/lightfield.h"

namespace odibr {

enum class DepthRepair { Auto, On, Off };

struct DepthRepairSettings {
    DepthRepair mode = DepthRepair::Auto;
    // Pixels whose 9×9 neighbourhood spans more than this fraction of inverse depth lie in a
    // depth edge's zone (the surfels' same-surface rule).
    float edge_threshold = 0.05f;
    // Under Auto, a camera is repaired where fewer than this share of its depth steps are
    // sharp (exact depth steps between two pixels; soft edges spread the step over several).
    float sharp_share = 0.5f;
    // The nearest inputs whose colour decides a ramp pixel's depth.
    int neighbours = 10;
    // The radius, in pixels, that ramp pixels look for reliable neighbours in.
    int search_radius = 12;
    // Colour distance (sRGB, a fraction of full scale) at which a neighbour's weight falls to
    // e^-1/2, and the weight share below which a ramp pixel's colour counts as no neighbour's.
    float color_sigma = 0.06f;
    float min_color_weight = 0.05f;
};

struct DepthRepairStats {
    std::string input;                 // the view's camera name
    std::size_t edge_zone_pixels = 0;  // pixels in a depth edge's zone
    std::size_t ramp_pixels = 0;       // ... of them, on a ramp
    std::size_t steps = 0;             // 4-neighbours more than edge_threshold apart
    std::size_t sharp_steps = 0;       // ... of them, steps between two pixels
    double noise = 0;                  // the estimated relative noise of inverse depth
    bool repaired = false;             // the camera's depth was changed
    std::size_t changed = 0;           // ramp pixels given a side's depth
    std::size_t kept = 0;              // ramp pixels nothing placed, left as they were

    [[nodiscard]] double sharpShare() const {
        return steps ? double(sharp_steps) / double(steps) : 1.0;
    }
    [[nodiscard]] double rampShare() const {
        return edge_zone_pixels ? double(ramp_pixels) / double(edge_zone_pixels) : 0.0;
    }
};

struct DepthRepairResult {
    DepthRepairStats stats;
    Image depth;  // the repaired depth where stats.repaired; else empty
};

// What the stage finds in each view's depth and, where it repairs it, the repaired depth.
[[nodiscard]] std::vector<DepthRepairResult> repairedDepths(
    const LightField& light_field, const DepthRepairSettings& settings = {});
// Repairs every view of a light field in place, as the settings say; one entry per view.
std::vector<DepthRepairStats> repairDepth(LightField& light_field,
                                          const DepthRepairSettings& settings = {});
[[nodiscard]] const char* depthRepairName(DepthRepair mode);
[[nodiscard]] std::optional<DepthRepair> depthRepairFromName(const std::string& name);

}  // namespace odibr
