// Cube rig: N × N cameras per face; with rounding, the cube is the set of points within R of
// a smaller box (edge SIZE − 2R), every camera is moved onto that rounded surface and turned
// along its normal, and rows of cameras are added on the edges and at the corners.

#include <cmath>

#include "odibr/rig.h"

namespace odibr {

std::vector<RigPose> rigPoses(const CubeRig& rig) {
    const double h = rig.size / 2, r = rig.rounding;
    std::vector<double> cells;  // cell centres along one edge
    for (int i = 0; i < rig.n; ++i) cells.push_back(-h + (i + 0.5) * rig.size / rig.n);

    // Points on the sharp cube's surface; face points carry their face normal, which is
    // their axis unless rounding turns them.
    std::vector<RigPose> sharp;
    for (int axis = 0; axis < 3; ++axis) {
        for (double sign : {1.0, -1.0}) {
            const int a = (axis + 1) % 3, b = (axis + 2) % 3;
            for (double s : cells) {
                for (double t : cells) {
                    Vec3d p;
                    p[axis] = sign * h, p[a] = s, p[b] = t;
                    sharp.push_back({p, sign * Vec3d::Unit(axis)});
                }
            }
        }
    }
    if (r > 0) {
        for (int axis = 0; axis < 3; ++axis) {
            const int a = (axis + 1) % 3, b = (axis + 2) % 3;
            for (double sa : {1.0, -1.0}) {
                for (double sb : {1.0, -1.0}) {
                    for (double s : cells) {
                        Vec3d p;
                        p[axis] = s, p[a] = sa * h, p[b] = sb * h;
                        sharp.push_back({p, Vec3d::Zero()});
                    }
                }
            }
        }
        for (int corner = 0; corner < 8; ++corner) {
            sharp.push_back({Vec3d(corner & 1 ? h : -h, corner & 2 ? h : -h, corner & 4 ? h : -h),
                             Vec3d::Zero()});
        }
    }

    std::vector<RigPose> poses;
    const double inner = h - r;
    for (const RigPose& s : sharp) {
        Vec3d position = s.position, n = s.axis;
        if (r > 0) {
            // The nearest point of the inner box; the rounded surface lies R beyond it.
            const Vec3d q = s.position.cwiseMax(-inner).cwiseMin(inner);
            n = (s.position - q).normalized();
            position = q + r * n;
        }
        poses.push_back({position, rig.facing == Facing::Outward ? n : Vec3d(-n)});
    }
    return poses;
}

}  // namespace odibr
