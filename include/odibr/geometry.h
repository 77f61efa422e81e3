#pragma once
// Vector and matrix types used across odibr (Eigen, fixed size).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace odibr {

using Vec2d = Eigen::Vector2d;
using Vec3d = Eigen::Vector3d;
using Vec3f = Eigen::Vector3f;
using Mat3d = Eigen::Matrix3d;
using Mat3f = Eigen::Matrix3f;
using Mat4d = Eigen::Matrix4d;

constexpr double kPi = 3.14159265358979323846;
inline double degrees(double radians) {
    return radians * 180.0 / kPi;
}
inline double radians(double degrees) {
    return degrees * kPi / 180.0;
}

}  // namespace odibr
