#include "odibr/surfels.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace odibr {
namespace {

// Camera-frame geometry of one view, evaluated once per pixel and per pixel corner.
class ViewGeometry {
public:
    explicit ViewGeometry(const View& view)
        : m_cam(view.camera()), m_depth(view.depth), m_w(m_cam.width), m_h(m_cam.height) {}

    [[nodiscard]] bool valid(int x, int y) const {
        return x >= 0 && y >= 0 && x < m_w && y < m_h && m_depth.at(x, y) > 0;
    }
    [[nodiscard]] float depth(int x, int y) const { return m_depth.at(x, y); }
    [[nodiscard]] Vec3d point(int x, int y) const {
        return m_cam.unprojectCamera({x + 0.5, y + 0.5}, m_depth.at(x, y));
    }
    [[nodiscard]] Vec3d cornerDirection(int x, int y) const {
        return m_cam.directionCamera({double(x), double(y)});
    }

    // Tangent along one image axis from the neighbours on the same surface, if any.
    [[nodiscard]] std::optional<Vec3d> tangent(int x, int y, int dx, int dy, float threshold) const {
        const float z = depth(x, y);
        const bool after = valid(x + dx, y + dy) && sameSurface(z, depth(x + dx, y + dy), threshold);
        const bool before = valid(x - dx, y - dy) && sameSurface(z, depth(x - dx, y - dy), threshold);
        if (after && before) return point(x + dx, y + dy) - point(x - dx, y - dy);
        if (after) return point(x + dx, y + dy) - point(x, y);
        if (before) return point(x, y) - point(x - dx, y - dy);
        return std::nullopt;
    }

    // Whether some 8-neighbour inside the image is missing or on another surface.
    [[nodiscard]] bool touchesEdge(int x, int y, float threshold) const {
        const float z = depth(x, y);
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
                const int nx = x + dx, ny = y + dy;
                if (nx < 0 || ny < 0 || nx >= m_w || ny >= m_h) continue;
                if (!valid(nx, ny) || !sameSurface(z, depth(nx, ny), threshold)) return true;
            }
        }
        return false;
    }

    // Whether the pixel is on the near side of a depth edge: some 4-neighbour is missing or
    // lies on a farther surface.
    [[nodiscard]] bool silhouette(int x, int y, float threshold) const {
        const float z = depth(x, y);
        const int offsets[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
        for (const auto& o : offsets) {
            const int nx = x + o[0], ny = y + o[1];
            if (nx < 0 || ny < 0 || nx >= m_w || ny >= m_h) continue;  // the image border is no edge
            if (!valid(nx, ny)) return true;
            const float zn = depth(nx, ny);
            if (zn > z && !sameSurface(z, zn, threshold)) return true;
        }
        return false;
    }

private:
    const Camera& m_cam;
    const Image& m_depth;
    int m_w, m_h;
};

// Farthest point where a pixel-corner ray meets the disc's plane; nullopt when a corner ray
// runs (nearly) parallel to the plane or meets it behind the camera.
std::optional<double> footprintRadius(const Vec3d& centre, const Vec3d& normal,
                                      const Vec3d* corners) {
    double radius = 0;
    const double plane = centre.dot(normal);
    for (int k = 0; k < 4; ++k) {
        const double denom = corners[k].dot(normal);
        if (std::abs(denom) < 1e-12) return std::nullopt;
        const double s = plane / denom;
        if (!(s > 0)) return std::nullopt;
        radius = std::max(radius, (corners[k] * s - centre).norm());
    }
    return radius;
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
    set.normals.assign(3 * n + 4, 0.0f);
    set.pixels.resize(n);
    set.edge_pixels.assign(std::size_t(w) * h, 0);

    const Mat3d R = cam.R_wc;
    const Vec3d C = cam.C - origin;
    tbb::parallel_for(0, h, [&](int y) {
        std::uint32_t slot = row_start[y];
        for (int x = 0; x < w; ++x) {
            if (!geometry.valid(x, y)) continue;
            const Vec3d p = geometry.point(x, y);
            const auto tx = geometry.tangent(x, y, 1, 0, settings.edge_threshold);
            const auto ty = geometry.tangent(x, y, 0, 1, settings.edge_threshold);
            const Vec3d facing = -p.normalized();
            Vec3d normal = facing;
            if (tx && ty) {
                const Vec3d cross = tx->cross(*ty);
                if (cross.squaredNorm() > 0) normal = cross.normalized();
                if (normal.dot(facing) < 0) normal = -normal;
            }
            const Vec3d corners[4] = {geometry.cornerDirection(x, y),
                                      geometry.cornerDirection(x + 1, y),
                                      geometry.cornerDirection(x, y + 1),
                                      geometry.cornerDirection(x + 1, y + 1)};
            const double fronto = footprintRadius(p, facing, corners).value_or(0.0);
            const double cap = settings.max_stretch * fronto;
            double radius = std::min(footprintRadius(p, normal, corners).value_or(cap), cap);
            // A disc circumscribes its pixel; on a silhouette that would grow the near surface
            // over the far one by up to 0.7 px, so silhouette discs are inscribed instead.
            if (geometry.silhouette(x, y, settings.edge_threshold)) radius *= std::sqrt(0.5);

            const Vec3d centre = R * p + C;
            const Vec3d n_world = R * normal;
            float* c = &set.centres[4 * std::size_t(slot)];
            c[0] = float(centre.x()), c[1] = float(centre.y()), c[2] = float(centre.z());
            c[3] = float(radius);
            float* nn = &set.normals[3 * std::size_t(slot)];
            nn[0] = float(n_world.x()), nn[1] = float(n_world.y()), nn[2] = float(n_world.z());
            set.pixels[slot] = std::uint32_t(y) * std::uint32_t(w) + std::uint32_t(x);
            set.edge_pixels[set.pixels[slot]] = geometry.touchesEdge(x, y, settings.edge_threshold);
            ++slot;
        }
    });
    return set;
}

}  // namespace odibr
