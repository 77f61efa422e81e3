// The culling cones: which input cameras' windows some ray of a view, or of a tile of it, can
// cross.

#include <algorithm>

#include "odibr/disk_window.h"

namespace odibr {

namespace {

double angleBetween(const Vec3d& a, const Vec3d& b) {
    return std::acos(std::clamp(a.dot(b), -1.0, 1.0));
}

}  // namespace

ViewCone pixelRegionCone(const Camera& view, int x0, int y0, int x1, int y1) {
    const Vec3d apex = view.C;
    if (view.projection == Projection::Equirectangular &&
        (x1 - x0) * (view.hor_max_deg - view.hor_min_deg) / view.width > 90.0) {
        return {apex, view.axis(), kPi};  // too wide for a useful cone
    }
    // The widest rays of a pixel rectangle lie on its border (the projections are monotonic
    // over any rectangle narrower than a hemisphere); sample the border's pixel corners, edge
    // by edge. Margin: the largest angle between neighbouring samples of an edge covers the
    // rays between them.
    std::vector<Vec3d> border;
    double gap = 0;
    const auto sampleEdge = [&](const Vec2d& from, const Vec2d& to, int steps) {
        for (int i = 0; i <= steps; ++i) {
            border.push_back(view.rayDirection(from + (to - from) * (double(i) / steps)));
            if (i > 0) gap = std::max(gap, angleBetween(border.back(), border[border.size() - 2]));
        }
    };
    const int steps_x = std::min(x1 - x0, 64), steps_y = std::min(y1 - y0, 64);
    sampleEdge(Vec2d(x0, y0), Vec2d(x1, y0), steps_x);
    sampleEdge(Vec2d(x0, y1), Vec2d(x1, y1), steps_x);
    sampleEdge(Vec2d(x0, y0), Vec2d(x0, y1), steps_y);
    sampleEdge(Vec2d(x1, y0), Vec2d(x1, y1), steps_y);
    Vec3d sum = Vec3d::Zero();
    for (const Vec3d& d : border) sum += d;
    if (sum.norm() < 1e-9) return {apex, view.axis(), kPi};
    const Vec3d axis = sum.normalized();
    double widest = 0;
    for (const Vec3d& d : border) widest = std::max(widest, angleBetween(axis, d));
    return {apex, axis, std::min(kPi, widest + gap + 1e-6)};
}

ViewCone viewCone(const Camera& view) {
    return pixelRegionCone(view, 0, 0, view.width, view.height);
}

std::vector<int> camerasWithinWindow(const ViewCone& cone, const std::vector<Camera>& inputs,
                                     double radius, const std::vector<int>* among) {
    std::vector<int> active;
    const auto consider = [&](int i) {
        const Camera& in = inputs[i];
        // Some ray must run the way the camera looks (dot(d, a) > 0).
        const Vec3d axis = in.windowAxis();
        if (axis.squaredNorm() > 0 && angleBetween(cone.axis, axis) >= kPi / 2 + cone.half_angle) {
            return;
        }
        const Vec3d to_centre = in.C - cone.apex;
        const double distance = to_centre.norm();
        if (distance > radius) {
            // Lines through the disk lie within asin(R / distance) of the line to C, taken
            // either way along it (the crossing may lie behind the apex).
            const Vec3d u = to_centre / distance;
            const double disk = std::asin(radius / distance);
            if (angleBetween(cone.axis, u) > cone.half_angle + disk &&
                angleBetween(cone.axis, -u) > cone.half_angle + disk) {
                return;
            }
        }
        active.push_back(i);
    };
    if (among) {
        for (int i : *among) consider(i);
    } else {
        for (int i = 0; i < int(inputs.size()); ++i) consider(i);
    }
    return active;
}

}  // namespace odibr
