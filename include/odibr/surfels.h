#pragma once
// Surfels of one input view: one oriented disc per valid depth pixel. The centre is the
// unprojected pixel centre; the normal comes from neighbouring points on the same surface
// (relative depth jump below a threshold), else the disc faces the camera; the radius is the
// distance from the centre to the farthest corner of the pixel's footprint on the disc's
// plane, so that neighbours overlap without cracks, capped at grazing angles. Depth
// discontinuities are never bridged: each side keeps its own pixel-sized discs and the gap
// between them stays a hole. No colour is stored: renderers sample the view's image.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "odibr/geometry.h"
#include "odibr/lightfield.h"

namespace odibr {

struct SurfelSettings {
    // Neighbours whose depths differ by more than this fraction lie on different surfaces.
    float edge_threshold = 0.05f;
    // Largest disc radius as a multiple of the camera-facing footprint (1 / cos 80°).
    float max_stretch = 5.76f;
};

struct SurfelSet {
    // Per surfel, (x, y, z, radius) relative to `origin` and a unit normal; the layouts are
    // those of Embree's point buffers, padded at the end as Embree requires for shared buffers.
    std::vector<float> centres;         // 4 floats per surfel
    std::vector<float> normals;         // 3 floats per surfel
    std::vector<std::uint32_t> pixels;  // the pixel index (y * width + x) of each surfel
    // Per pixel of the view: 1 where a depth edge touches the pixel (some 8-neighbour is
    // missing or on another surface). Such pixels' colours mix both sides of the edge.
    std::vector<std::uint8_t> edge_pixels;
    Vec3d origin = Vec3d::Zero();

    [[nodiscard]] std::size_t size() const { return pixels.size(); }
    [[nodiscard]] std::size_t bytes() const {
        return centres.capacity() * sizeof(float) + normals.capacity() * sizeof(float) +
               pixels.capacity() * sizeof(std::uint32_t) + edge_pixels.capacity();
    }
    [[nodiscard]] Vec3f centre(std::size_t i) const {
        return {centres[4 * i], centres[4 * i + 1], centres[4 * i + 2]};
    }
    [[nodiscard]] float radius(std::size_t i) const { return centres[4 * i + 3]; }
    [[nodiscard]] Vec3f normal(std::size_t i) const {
        return {normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]};
    }
};

// Whether two depths belong to the same surface under the relative-jump rule.
[[nodiscard]] inline bool sameSurface(float a, float b, float threshold) {
    const float lo = a < b ? a : b, hi = a < b ? b : a;
    return hi - lo <= threshold * lo;
}

// Builds the surfels of a view, with positions relative to `origin` (the rig centre) so that
// float32 keeps sub-millimetre precision far from the world origin.
[[nodiscard]] SurfelSet buildSurfels(const View& view, const Vec3d& origin,
                                     const SurfelSettings& settings = {});

}  // namespace odibr
