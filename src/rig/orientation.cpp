// The roll convention: which way a rig camera's image is up.

#include "odibr/rig.h"

namespace odibr {

Mat3d rotationLookingAlong(const Vec3d& axis) {
    const Vec3d forward = axis.normalized();
    // World +Z is the image's up unless the camera looks (almost) straight along it; there
    // up is the limit of pitch ∓90° at yaw 0: −X looking up, +X looking down.
    Vec3d up = Vec3d::UnitZ();
    if (forward.cross(up).norm() < 1e-9) up = Vec3d(forward.z() > 0 ? -1 : 1, 0, 0);
    const Vec3d right = forward.cross(up).normalized();  // OpenCV x = y × z with y = −up
    const Vec3d down = forward.cross(right);
    Mat3d R;
    R.col(0) = right;
    R.col(1) = down;
    R.col(2) = forward;
    return R;
}

}  // namespace odibr
