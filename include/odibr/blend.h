#pragma once
// The blending policy both renderers share: which samples of one output pixel blend (the
// z-band), how much each weighs (disk window × detail × edge confidence), and the same-surface
// rule behind both. The renderers differ only in how they find a pixel's samples: the ray
// renderer by first hits of surfels, the forward warper by projecting every input pixel.

#include <algorithm>
#include <cmath>

#include "odibr/depth_codec.h"
#include "odibr/disk_window.h"
#include "odibr/image.h"

namespace odibr {

// Neighbouring depths that differ by more than this fraction lie on different surfaces. The
// z-band, the surfels' and the edge fixer's edge tests and the inpainter's background test all
// use it.
constexpr float kSameSurfaceThreshold = 0.05f;
constexpr float kDefaultZBand = kSameSurfaceThreshold;

// Whether two depths belong to the same surface under the relative-jump rule.
[[nodiscard]] inline bool sameSurface(float a, float b, float threshold) {
    const float lo = a < b ? a : b, hi = a < b ? b : a;
    return hi - lo <= threshold * lo;
}

// Planarity in inverse depth: on a plane, 1/z (depth-map value) is affine in pixel coordinates,
// so three pixels in a row along an image axis lie on one plane when their inverse depths are
// collinear: the two steps agree within this fraction of their mean. Ground seen at grazing
// angles jumps by more than the same-surface threshold from row to row and passes it; a depth
// edge (a step, not a slope) does not.
constexpr double kCollinearTolerance = 0.1;

[[nodiscard]] inline bool inverseDepthsCollinear(float before, float at, float after) {
    const double step_in = 1.0 / at - 1.0 / before, step_out = 1.0 / after - 1.0 / at;
    return std::abs(step_out - step_in) <=
           kCollinearTolerance * 0.5 * (std::abs(step_in) + std::abs(step_out));
}

// Whether the valid pixels (x, y) and (x + dx, y + dy) of a depth image lie on one surface:
// a relative jump within the threshold, or the four pixels on the axis through both, from
// (x − dx, y − dy) to (x + 2dx, y + 2dy), one plane (collinear inverse depths on both sides
// of the pair). Needing both sides keeps a single pixel of depth between two surfaces an edge.
// Inline, as both are called per pixel and neighbour by the surfel builder and the edge band.
[[nodiscard]] inline bool sameSurfaceAlong(const Image& depth, int x, int y, int dx, int dy,
                                           float threshold) {
    const float z = depth.at(x, y), next = depth.at(x + dx, y + dy);
    if (sameSurface(z, next, threshold)) return true;
    const auto valid = [&](int px, int py) {
        return px >= 0 && py >= 0 && px < depth.width && py < depth.height &&
               isValidDepth(depth.at(px, py));
    };
    if (!valid(x - dx, y - dy) || !valid(x + 2 * dx, y + 2 * dy)) return false;
    return inverseDepthsCollinear(depth.at(x - dx, y - dy), z, next) &&
           inverseDepthsCollinear(z, next, depth.at(x + 2 * dx, y + 2 * dy));
}

// The z-band rule: of the samples that land on one output pixel the nearest wins, and those
// within a relative band behind it blend with it.
[[nodiscard]] inline bool withinZBand(float z, float z_front, float band) {
    return z <= z_front * (1.0f + band);
}

// Surfaces seen more obliquely than 80° count as seen at 80° wherever a footprint grows with
// 1 / cos: the surfels' disc radii and the detail factor's view footprint.
constexpr double kGrazingCosine = 0.17364817766693033;  // cos 80°

// Whether pixel (x, y) of a depth image touches a depth edge: some 8-neighbour inside the image
// has no valid depth or lies on another surface (sameSurfaceAlong). Such a pixel's colour
// mixes both sides.
[[nodiscard]] inline bool touchesDepthEdge(const Image& depth, int x, int y, float threshold) {
    for (int ny = y - 1; ny <= y + 1; ++ny) {
        for (int nx = x - 1; nx <= x + 1; ++nx) {
            if (nx < 0 || ny < 0 || nx >= depth.width || ny >= depth.height) continue;
            if (!isValidDepth(depth.at(nx, ny)) ||
                !sameSurfaceAlong(depth, x, y, nx - x, ny - y, threshold)) {
                return true;
            }
        }
    }
    return false;
}

// Relative weight of a colour sampled wholly from pixels that touch a depth edge: such
// colours mix both sides of the edge and yield to clean ones of other cameras.
constexpr double kEdgeColourWeight = 0.1;

// The blending weights of one sample (dissertation §4.5–4.6), from
//   window:     the camera's disk-window weight for the ray;
//   footprint:  the view pixel's footprint on the surface over the camera pixel's; a camera
//               that samples the surface k times more coarsely than the view (footprint
//               1/k) blurs it and weighs k^-4 (its pixel area, squared);
//   confidence: the share of the sample's colour taken from pixels untouched by depth edges
//               (touchesDepthEdge).
// Colour blends with window × detail × edge confidence; depth (and the film's weight image)
// with window × detail, since a colour mixed across an edge still lies on the hit surface.
struct SampleWeights {
    double colour;
    double depth;
};
[[nodiscard]] inline SampleWeights sampleWeights(double window, double footprint,
                                                 double confidence) {
    const double ratio = std::min(1.0, footprint);
    const double area_ratio = ratio * ratio;
    return {window * ((kEdgeColourWeight + (1 - kEdgeColourWeight) * confidence) * area_ratio *
                      area_ratio),
            window * (area_ratio * area_ratio)};
}

// How the renderers weigh and keep samples.
struct BlendSettings {
    DiskWindow window;
    float zband = kDefaultZBand;
};

}  // namespace odibr
