// Plane rig: a grid or hexagonal pattern in the world Y–Z plane looking along +X, optionally
// bent onto a sphere (convex for outward, concave for inward facing).

#include <cmath>

#include "odibr/error.h"
#include "odibr/rig.h"

namespace odibr {

std::vector<RigPose> rigPoses(const PlaneRig& rig) {
    // Pattern coordinates: u to the image right (world −Y), v up (world +Z), top row first.
    const bool hex = rig.pattern == PlanePattern::Hexagonal;
    const double row_step = hex ? rig.spacing * std::sqrt(3.0) / 2 : rig.spacing;
    std::vector<Vec2d> uv;
    Vec2d mean = Vec2d::Zero();
    for (int row = 0; row < rig.ny; ++row) {
        for (int col = 0; col < rig.nx; ++col) {
            const double shift = hex && row % 2 == 1 ? 0.5 : 0.0;
            uv.emplace_back((col + shift) * rig.spacing, -row * row_step);
            mean += uv.back();
        }
    }
    mean /= double(uv.size());

    std::vector<RigPose> poses;
    const double R = rig.curvature_radius;
    for (Vec2d p : uv) {
        p -= mean;
        if (R == 0) {
            poses.push_back({Vec3d(0, -p.x(), p.y()), Vec3d::UnitX()});
            continue;
        }
        // Arc lengths become angles on the sphere; beyond a quarter turn the plane folds over.
        const double a = p.x() / R, b = p.y() / R;
        if (std::abs(a) > kPi / 2 || std::abs(b) > kPi / 2) {
            throw Error("", "rig spec", rigSpecText(rig),
                        "curvature radius too small for the plane's extent");
        }
        if (rig.facing == Facing::Outward) {
            const Vec3d n(std::cos(b) * std::cos(a), -std::cos(b) * std::sin(a), std::sin(b));
            poses.push_back({Vec3d(-R, 0, 0) + R * n, n});
        } else {
            const Vec3d n(std::cos(b) * std::cos(a), std::cos(b) * std::sin(a), -std::sin(b));
            poses.push_back({Vec3d(R, 0, 0) - R * n, n});  // every axis passes through (R, 0, 0)
        }
    }
    return poses;
}

}  // namespace odibr
