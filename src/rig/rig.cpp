// A rig's cameras from its spec and camera settings.

#include <algorithm>
#include <string>

#include "odibr/rig.h"

namespace odibr {

std::vector<RigPose> rigPoses(const RigSpec& spec) {
    return std::visit([](const auto& rig) { return rigPoses(rig); }, spec);
}

std::vector<Camera> makeRig(const RigSpec& spec, const CameraSettings& settings,
                            const Vec3d& centre, const std::string& prefix) {
    const std::vector<RigPose> poses = rigPoses(spec);
    // Zero-padded numbers sort in rig order: v000 ... v041, or wider for large rigs.
    const int digits = std::max(3, int(std::to_string(poses.size() - 1).size()));
    std::vector<Camera> cameras;
    for (std::size_t i = 0; i < poses.size(); ++i) {
        std::string number = std::to_string(i);
        number.insert(0, digits - number.size(), '0');
        cameras.push_back(makeCamera(settings, prefix + number, centre + poses[i].position,
                                     rotationLookingAlong(poses[i].axis)));
    }
    return cameras;
}

}  // namespace odibr
