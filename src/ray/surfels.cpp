#include "ray/surfels.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

#include "odibr/depth_codec.h"

namespace odibr {
namespace {

// Camera-frame geometry of one view. The points and the rays through the pixel corners are
// evaluated once each: every pixel needs its own and its neighbours' points and the rays through
// its four corners.
class ViewGeometry {
  public:
    explicit ViewGeometry(const View& view)
        : m_cam(view.camera()),
          m_depth(view.depth),
          m_w(m_cam.width),
          m_h(m_cam.height),
          m_points(std::size_t(m_w) * m_h),
          m_corners(std::size_t(m_w + 1) * (m_h + 1)) {
        tbb::parallel_for(0, m_h + 1, [&](int y) {
            for (int x = 0; x <= m_w; ++x) {
                m_corners[std::size_t(y) * (m_w + 1) + x] =
                    m_cam.directionCamera({double(x), double(y)});
            }
            if (y == m_h) return;
            for (int x = 0; x < m_w; ++x) {
                const std::size_t p = std::size_t(y) * m_w + x;
                m_points[p] = m_cam.unprojectCamera({x + 0.5, y + 0.5}, m_depth.pixels[p]);
            }
        });
    }

    [[nodiscard]] bool valid(int x, int y) const {
        return x >= 0 && y >= 0 && x < m_w && y < m_h && isValidDepth(m_depth.at(x, y));
    }
    [[nodiscard]] float depth(int x, int y) const { return m_depth.at(x, y); }
    [[nodiscard]] const Vec3d& point(int x, int y) const {
        return m_points[std::size_t(y) * m_w + x];
    }
    [[nodiscard]] Vec3d centreDirection(int x, int y) const {
        return m_cam.directionCamera({x + 0.5, y + 0.5});
    }
    [[nodiscard]] const Vec3d& cornerDirection(int x, int y) const {
        return m_corners[std::size_t(y) * (m_w + 1) + x];
    }

    // Tangent along one image axis from the neighbours on the same surface, if any.
    [[nodiscard]] std::optional<Vec3d> tangent(int x, int y, int dx, int dy,
                                               float threshold) const {
        const bool after =
            valid(x + dx, y + dy) && sameSurfaceAlong(m_depth, x, y, dx, dy, threshold);
        const bool before =
            valid(x - dx, y - dy) && sameSurfaceAlong(m_depth, x, y, -dx, -dy, threshold);
        if (after && before) return point(x + dx, y + dy) - point(x - dx, y - dy);
        if (after) return point(x + dx, y + dy) - point(x, y);
        if (before) return point(x, y) - point(x - dx, y - dy);
        return std::nullopt;
    }

    // Whether the pixel's inverse depth is collinear with both neighbours' along both axes:
    // a plane, on which the footprint of the pixel is exact however grazing the view.
    [[nodiscard]] bool planar(int x, int y) const {
        const auto along = [&](int dx, int dy) {
            return valid(x - dx, y - dy) && valid(x + dx, y + dy) &&
                   inverseDepthsCollinear(depth(x - dx, y - dy), depth(x, y),
                                          depth(x + dx, y + dy));
        };
        return along(1, 0) && along(0, 1);
    }

    // Whether pixel (nx, ny) lies beyond a depth edge from a disc at depth z: missing, or
    // farther and on another surface, by the relative jump or, for a disc on a surface
    // (`plane` · p = `offset` in the camera frame), by the depth the plane predicts along the
    // pixel's ray (rows of a grazing plane jump by more than the threshold).
    [[nodiscard]] bool beyondEdge(int nx, int ny, float z, const Vec3d* plane, double offset,
                                  float threshold) const {
        if (!valid(nx, ny)) return true;
        const float zn = depth(nx, ny);
        if (zn <= z || sameSurface(z, zn, threshold)) return false;
        if (!plane) return true;
        const double predicted = depthOnPlane(m_cam, nx, ny, *plane, offset);
        return !(predicted > 0 && sameSurface(zn, float(predicted), threshold));
    }

    // Calls visit(direction, adjacent) with the camera-frame centre ray of every pixel within
    // `reach` pixels that lies beyond a depth edge from (x, y); `adjacent` for 8-neighbours.
    template <typename Visit>
    void forEachBeyondEdge(int x, int y, int reach, const Vec3d* plane, double offset,
                           float threshold, Visit&& visit) const {
        const float z = depth(x, y);
        for (int ny = std::max(0, y - reach); ny <= std::min(m_h - 1, y + reach); ++ny) {
            for (int nx = std::max(0, x - reach); nx <= std::min(m_w - 1, x + reach); ++nx) {
                if (beyondEdge(nx, ny, z, plane, offset, threshold)) {
                    const bool adjacent = std::abs(nx - x) <= 1 && std::abs(ny - y) <= 1;
                    visit(centreDirection(nx, ny), adjacent);
                }
            }
        }
    }

  private:
    const Camera& m_cam;
    const Image& m_depth;
    int m_w, m_h;
    std::vector<Vec3d> m_points, m_corners;
};

// Where the four corner rays of a pixel ((x, y), (x+1, y), (x, y+1), (x+1, y+1)) meet the
// disc's plane; nullopt when one runs (nearly) parallel to it or meets it behind the camera.
std::optional<std::array<Vec3d, 4>> footprintCorners(const Vec3d& centre, const Vec3d& normal,
                                                     const Vec3d* corner_rays) {
    std::array<Vec3d, 4> points;
    const double plane = centre.dot(normal);
    for (int k = 0; k < 4; ++k) {
        const double denom = corner_rays[k].dot(normal);
        if (std::abs(denom) < 1e-12) return std::nullopt;
        const double s = plane / denom;
        if (!(s > 0)) return std::nullopt;
        points[k] = corner_rays[k] * s;
    }
    return points;
}

// The disc that covers the pixel's footprint: its farthest corner, and the margin of
// discCoverMargin.
double circumradius(const Vec3d& centre, const std::array<Vec3d, 4>& corners,
                    const Vec3d& rebased) {
    double radius = 0;
    for (const Vec3d& c : corners) radius = std::max(radius, (c - centre).norm());
    return radius + discCoverMargin(radius, rebased.norm());
}

// Sets kSmoothBlock where all 4 × 4 pixels around a pixel have depth and no edge flag. Rows
// run in parallel: the edge flags are read from a copy, not from the bytes being written.
void markSmoothBlocks(const ViewGeometry& geometry, int w, int h,
                      std::vector<std::uint8_t>& flags) {
    const std::vector<std::uint8_t> edges = flags;
    const auto smooth = [&](int x, int y) {
        return geometry.valid(x, y) && !(edges[std::size_t(y) * w + x] & kEdgePixel);
    };
    tbb::parallel_for(1, h - 2, [&](int y) {
        for (int x = 1; x < w - 2; ++x) {
            bool all = true;
            for (int j = -1; j <= 2 && all; ++j) {
                for (int i = -1; i <= 2 && all; ++i) all = smooth(x + i, y + j);
            }
            if (all) flags[std::size_t(y) * w + x] |= kSmoothBlock;
        }
    });
}

}  // namespace

SurfelSet buildSurfels(const View& view, const Vec3d& origin, const SurfelSettings& settings) {
    const Camera& cam = view.camera();
    const ViewGeometry geometry(view);
    const int w = cam.width, h = cam.height;

    // Valid pixels get consecutive surfel slots in scanline order.
    std::vector<std::uint32_t> row_start(h + 1, 0);
    for (int y = 0; y < h; ++y) {
        std::uint32_t count = 0;
        for (int x = 0; x < w; ++x) count += geometry.valid(x, y);
        row_start[y + 1] = row_start[y] + count;
    }
    const std::size_t n = row_start[h];
    SurfelSet set;
    set.origin = origin;
    // Embree reads shared buffers 16 bytes at a time: pad past the last element.
    set.centres.assign(4 * n + 4, 0.0f);
    set.normals.assign(4 * n + 4, 0.0f);
    set.count = n;
    set.pixel_flags.assign(std::size_t(w) * h, 0);
    set.surfel_of_pixel.assign(std::size_t(w) * h, kNoSurfel);

    const Mat3d R = cam.R_wc;
    const Vec3d C = cam.C - origin;
    tbb::parallel_for(0, h, [&](int y) {
        std::uint32_t slot = row_start[y];
        for (int x = 0; x < w; ++x) {
            if (!geometry.valid(x, y)) continue;
            const Vec3d& p = geometry.point(x, y);
            const auto tx = geometry.tangent(x, y, 1, 0, settings.edge_threshold);
            const auto ty = geometry.tangent(x, y, 0, 1, settings.edge_threshold);
            const Vec3d facing = -p.normalized();
            Vec3d normal = facing;
            bool on_surface = false;
            if (tx && ty) {
                const Vec3d cross = tx->cross(*ty);
                on_surface = cross.squaredNorm() > 0;
                if (on_surface) normal = cross.normalized();
                if (normal.dot(facing) < 0) normal = -normal;
            }
            const Vec3d corners[4] = {
                geometry.cornerDirection(x, y), geometry.cornerDirection(x + 1, y),
                geometry.cornerDirection(x, y + 1), geometry.cornerDirection(x + 1, y + 1)};
            const Vec3d rebased = R * p + C;
            const auto fronto = footprintCorners(p, facing, corners);
            const double fronto_radius = fronto ? circumradius(p, *fronto, rebased) : 0.0;
            const double cap = settings.max_stretch * fronto_radius;
            const auto footprint = footprintCorners(p, normal, corners);
            double radius = footprint ? circumradius(p, *footprint, rebased) : cap;
            // The footprint is estimated from neighbours, and capped, except on a proven plane:
            // there it is exact, and a capped disc seen beyond the grazing cap would leave gaps
            // between rows. Beside a plane's horizon the footprint grows without bound (and with
            // it the neighbourhood searched below): there the plane's own, larger cap binds.
            const bool proven_plane = footprint && on_surface && geometry.planar(x, y);
            radius = std::min(radius, proven_plane ? kMaxPlaneStretch * fronto_radius : cap);
            // A disc circumscribes its pixel's footprint and, where the footprint is long and
            // thin, reaches pixels on either side of it. It must never cover the ray of a pixel
            // across a depth edge, which would grow the near surface over the far one: toward
            // a neighbour it stops halfway (where the edge lies), before farther pixels just
            // short of their rays.
            // The disc's radius in pixel pitches (the fronto-parallel footprint's circumradius is
            // half a diagonal).
            const auto pitches = [&] {
                return radius / std::max(fronto ? fronto_radius : radius, 1e-30) * std::sqrt(0.5);
            };
            const int reach = int(std::ceil(pitches()));
            const double plane = p.dot(normal);
            geometry.forEachBeyondEdge(
                x, y, reach, on_surface ? &normal : nullptr, plane, settings.edge_threshold,
                [&](const Vec3d& ray, bool adjacent) {
                    const double denom = ray.dot(normal);
                    const double s = std::abs(denom) < 1e-12 ? -1.0 : plane / denom;
                    const double share = adjacent ? 0.5 : 0.95;
                    // A ray that never meets the disc's plane (above the horizon of a grazing
                    // plane) cannot be covered by it.
                    if (s > 0) radius = std::min(radius, share * (ray * s - p).norm());
                });
            const Vec3d n_world = R * normal;
            float* c = &set.centres[4 * std::size_t(slot)];
            c[0] = float(rebased.x()), c[1] = float(rebased.y()), c[2] = float(rebased.z());
            c[3] = float(radius);
            float* nn = &set.normals[4 * std::size_t(slot)];
            nn[0] = float(n_world.x()), nn[1] = float(n_world.y()), nn[2] = float(n_world.z());
            const std::uint32_t pixel = std::uint32_t(y) * std::uint32_t(w) + std::uint32_t(x);
            std::memcpy(&nn[3], &pixel, sizeof pixel);
            set.surfel_of_pixel[pixel] = slot;
            // After the cuts above, for a lookup of the discs a ray may meet near a pixel.
            const int half_pitches = int(std::ceil(2 * pitches()));
            set.pixel_flags[pixel] =
                std::uint8_t(std::clamp(half_pitches, 1, kMaxDiscReach) << kDiscReachShift);
            if (touchesDepthEdge(view.depth, x, y, settings.edge_threshold)) {
                set.pixel_flags[pixel] |= kEdgePixel;
            }
            ++slot;
        }
    });
    markSmoothBlocks(geometry, w, h, set.pixel_flags);
    return set;
}

}  // namespace odibr
