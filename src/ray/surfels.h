#pragma once
// Surfels of one input view: one oriented disc per valid depth pixel. The centre is the
// unprojected pixel centre; the normal comes from neighbouring points on the same surface
// (relative depth jump below a threshold, or collinear inverse depths: sameSurfaceAlong), else
// the disc faces the camera; the radius is the distance from the centre to the farthest corner
// of the pixel's footprint on the disc's plane (and a rounding margin), so that neighbours
// overlap without cracks, capped at grazing angles (on a proven plane only beside its horizon,
// where the footprint grows without bound). Depth
// discontinuities are never bridged: each side keeps its own pixel-sized discs and the gap
// between them stays a hole. No colour is stored: renderers sample the view's image.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "odibr/geometry.h"
#include "odibr/lightfield.h"
#include "odibr/render.h"

namespace odibr {

enum PixelFlag : std::uint8_t {
    // A depth edge touches the pixel (some 8-neighbour is missing or on another surface): its
    // colour mixes both sides of the edge.
    kEdgePixel = 1,
    // The 4 × 4 pixels from (x − 1, y − 1) to (x + 2, y + 2) all have depth and none is an edge
    // pixel: one smooth surface, which a sample there may interpolate without checking depths.
    kSmoothBlock = 2,
};
// Bits 2–4: the pixel's disc radius in half pixel pitches, rounded up (1 to kMaxDiscReach; more
// is recorded as kMaxDiscReach), 0 for a pixel without a disc: how far from its own pixel centre,
// across the image, the disc may cover a ray.
constexpr int kDiscReachShift = 2;
constexpr int kMaxDiscReach = 7;
[[nodiscard]] inline double discReachPixels(std::uint8_t flags) {
    return 0.5 * ((flags >> kDiscReachShift) & 7);
}

// How much a disc outgrows its pixel's footprint (of circumradius `radius`, `distance` from the
// rig centre). A ray through a pixel corner lies exactly as far from the discs around it as
// their radius (on a flat wall, from all four); the margin outgrows the float rounding of the
// disc's radius and centre and of the hit point, so that one of them meets the ray.
[[nodiscard]] inline double discCoverMargin(double radius, double distance) {
    return 1e-5 * radius + 4 * double(std::numeric_limits<float>::epsilon()) * distance;
}

// The largest disc on a proven plane, in camera-facing footprints: it bounds the neighbourhood
// a disc is cut against (and so the cost of building) beside the plane's horizon, where only
// the last few rows of pixels have longer footprints.
constexpr double kMaxPlaneStretch = 32;

constexpr std::uint32_t kNoSurfel = 0xFFFFFFFFu;

struct SurfelSet {
    // Per surfel, (x, y, z, radius) relative to `origin`, and a unit normal followed by the
    // bits of the surfel's pixel index (y * width + x): the layouts of Embree's point buffers
    // (strides of 16 bytes), padded at the end as Embree requires for shared buffers. The
    // pixel index shares the normal's cache line, which the intersection has just read.
    std::vector<float> centres;  // 4 floats per surfel
    std::vector<float> normals;  // 4 floats per surfel
    // Per pixel of the view, PixelFlag bits, and its surfel (kNoSurfel where the pixel has no
    // depth): a point projected into the view finds the disc that covers it.
    std::vector<std::uint8_t> pixel_flags;
    std::vector<std::uint32_t> surfel_of_pixel;
    Vec3d origin = Vec3d::Zero();
    std::size_t count = 0;

    [[nodiscard]] std::size_t size() const { return count; }
    [[nodiscard]] std::size_t bytes() const {
        return centres.capacity() * sizeof(float) + normals.capacity() * sizeof(float) +
               pixel_flags.capacity() + surfel_of_pixel.capacity() * sizeof(std::uint32_t);
    }
    [[nodiscard]] std::uint32_t pixel(std::size_t i) const {
        std::uint32_t index;
        std::memcpy(&index, &normals[4 * i + 3], sizeof index);
        return index;
    }
    [[nodiscard]] Vec3f centre(std::size_t i) const {
        return {centres[4 * i], centres[4 * i + 1], centres[4 * i + 2]};
    }
    [[nodiscard]] float radius(std::size_t i) const { return centres[4 * i + 3]; }
    [[nodiscard]] Vec3f normal(std::size_t i) const {
        return {normals[4 * i], normals[4 * i + 1], normals[4 * i + 2]};
    }
};

// The depth-map value a camera records at pixel (x, y) on the plane normal · p = offset (camera
// frame), 0 where the pixel's ray runs parallel to the plane or meets it behind the camera:
// whether a pixel lies on a disc's plane, where neighbouring depths of a slanted surface differ
// by more than the same-surface rule allows.
[[nodiscard]] inline double depthOnPlane(const Camera& cam, int x, int y, const Vec3d& normal,
                                         double offset) {
    const double denom = cam.directionCamera({x + 0.5, y + 0.5}).dot(normal);
    const double predicted = std::abs(denom) < 1e-12 ? 0.0 : offset / denom;
    return predicted > 0 ? predicted : 0.0;
}

// Builds the surfels of a view, with positions relative to `origin` (the rig centre) so that
// float32 keeps sub-millimetre precision far from the world origin.
[[nodiscard]] SurfelSet buildSurfels(const View& view, const Vec3d& origin,
                                     const SurfelSettings& settings = {});

}  // namespace odibr
