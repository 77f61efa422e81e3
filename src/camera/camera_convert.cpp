#include "odibr/camera_convert.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace odibr {
namespace {

// Columns: the OpenCV camera axes (right, down, forward) in MPEG camera axes.
Mat3d mpegFromOpenCvAxes() {
    Mat3d m;
    m << 0, 0, 1,  //
        -1, 0, 0,  //
        0, -1, 0;
    return m;
}

// Columns: the OpenCV camera axes (right, down, forward) in OpenGL camera axes.
Mat3d openGlFromOpenCvAxes() {
    return Eigen::Vector3d(1, -1, -1).asDiagonal();
}

}  // namespace

Mat3d mpegRotation(const YawPitchRoll& a) {
    using Eigen::AngleAxisd;
    return (AngleAxisd(radians(a.yaw_deg), Vec3d::UnitZ()) *
            AngleAxisd(radians(a.pitch_deg), Vec3d::UnitY()) *
            AngleAxisd(radians(a.roll_deg), Vec3d::UnitX()))
        .toRotationMatrix();
}

Mat3d worldFromCameraFromMpeg(const YawPitchRoll& angles) {
    return mpegRotation(angles) * mpegFromOpenCvAxes();
}

YawPitchRoll mpegFromWorldFromCamera(const Mat3d& R_wc) {
    const Mat3d r = R_wc * mpegFromOpenCvAxes().transpose();
    // Yaw from the forward axis' heading; at gimbal lock (forward straight up or down) only
    // yaw − roll (or yaw + roll) is defined, and roll = 0 is chosen.
    const bool locked = r(0, 0) == 0 && r(1, 0) == 0;
    const double yaw = locked ? std::atan2(-r(0, 1), r(1, 1)) : std::atan2(r(1, 0), r(0, 0));
    // Pitch and roll from Rz(yaw)ᵀ·r = Ry(pitch)·Rx(roll), whose entries are all of order 1:
    // read off r directly, near the lock they would lose the digits that yaw and roll share.
    const double c = std::cos(yaw), s = std::sin(yaw);
    YawPitchRoll a;
    a.yaw_deg = degrees(yaw);
    a.pitch_deg = degrees(std::atan2(-r(2, 0), c * r(0, 0) + s * r(1, 0)));
    a.roll_deg = degrees(std::atan2(s * r(0, 2) - c * r(1, 2), c * r(1, 1) - s * r(0, 1)));
    return a;
}

YawPitchRoll mpegAnglesOf(const Mat3d& R_wc) {
    const YawPitchRoll exact = mpegFromWorldFromCamera(R_wc);
    // Decimal rounding through text, so that the angles are the ones a file would hold.
    const auto rounded = [](double v, int decimals) {
        char text[64];
        std::snprintf(text, sizeof text, "%.*f", decimals, v);
        return std::strtod(text, nullptr);
    };
    for (int decimals = 0; decimals <= 17; ++decimals) {
        const YawPitchRoll a{rounded(exact.yaw_deg, decimals), rounded(exact.pitch_deg, decimals),
                             rounded(exact.roll_deg, decimals)};
        if (worldFromCameraFromMpeg(a) == R_wc) return a;
    }
    return exact;
}

OpenCvExtrinsics toOpenCv(const Camera& camera) {
    const Mat3d R = camera.R_wc.transpose();
    return {R, -R * camera.C};
}

void setPoseFromOpenCv(Camera& camera, const OpenCvExtrinsics& e) {
    camera.R_wc = e.R.transpose();
    camera.C = -e.R.transpose() * e.t;
}

Mat3d toOpenCvK(const Camera& camera) {
    Mat3d K = Mat3d::Identity();
    K(0, 0) = camera.fx;
    K(1, 1) = camera.fy;
    K(0, 2) = camera.cx - 0.5;
    K(1, 2) = camera.cy - 0.5;
    return K;
}

void setIntrinsicsFromOpenCvK(Camera& camera, const Mat3d& K) {
    camera.fx = K(0, 0);
    camera.fy = K(1, 1);
    camera.cx = K(0, 2) + 0.5;
    camera.cy = K(1, 2) + 0.5;
}

Mat4d toOpenGlCameraToWorld(const Camera& camera) {
    Mat4d m = Mat4d::Identity();
    m.topLeftCorner<3, 3>() = camera.R_wc * openGlFromOpenCvAxes().transpose();
    m.topRightCorner<3, 1>() = camera.C;
    return m;
}

void setPoseFromOpenGl(Camera& camera, const Mat4d& camera_to_world) {
    camera.R_wc = camera_to_world.topLeftCorner<3, 3>() * openGlFromOpenCvAxes();
    camera.C = camera_to_world.topRightCorner<3, 1>();
}

}  // namespace odibr
