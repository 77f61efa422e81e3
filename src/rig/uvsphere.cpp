// UV-sphere rig: latitude rings whose camera count shrinks with cos(latitude), so that the
// cameras near the poles do not crowd together.

#include <algorithm>
#include <cmath>

#include "odibr/rig.h"

namespace odibr {

std::vector<RigPose> rigPoses(const UvSphereRig& rig) {
    std::vector<RigPose> poses;
    auto add = [&](const Vec3d& n) {
        poses.push_back({rig.radius * n, rig.facing == Facing::Outward ? n : Vec3d(-n)});
    };
    add(Vec3d::UnitZ());
    for (int ring = 1; ring < rig.rings; ++ring) {
        const double latitude = kPi / 2 - kPi * ring / rig.rings;
        const int count = std::max(1, int(std::lround(rig.segments * std::cos(latitude))));
        for (int k = 0; k < count; ++k) {
            const double azimuth = 2 * kPi * k / count;
            add({std::cos(latitude) * std::cos(azimuth), std::cos(latitude) * std::sin(azimuth),
                 std::sin(latitude)});
        }
    }
    add(-Vec3d::UnitZ());
    return poses;
}

}  // namespace odibr
