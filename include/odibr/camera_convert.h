#pragma once
// Conversions between odibr's camera pose (world-from-camera rotation in OpenCV axes, centre)
// and the conventions of the formats odibr reads and writes. This is the only place that
// knows about other axis conventions.
//
// MPEG immersive video / OMAF (RVS, TMIV, OpenDIBR): camera and world axes X forward, Y left,
//   Z up; Rotation = [yaw, pitch, roll] in degrees, R = Rz(yaw)·Ry(pitch)·Rx(roll) maps camera
//   to world; positive pitch looks down; Principle_point in continuous pixel coordinates.
// OpenCV: X_cam = R·X_world + t; K with the centre of pixel (col,row) at integer (col,row).
// OpenGL / Blender / NeRF transforms.json: 4×4 camera-to-world, camera looks down −Z, +Y up.

#include "odibr/camera.h"

namespace odibr {

struct YawPitchRoll {
    double yaw_deg = 0, pitch_deg = 0, roll_deg = 0;
};

// Rz(yaw)·Ry(pitch)·Rx(roll) in MPEG axes (camera-to-world).
[[nodiscard]] Mat3d mpegRotation(const YawPitchRoll& angles);
[[nodiscard]] Mat3d worldFromCameraFromMpeg(const YawPitchRoll& angles);
// Inverse of worldFromCameraFromMpeg(), exact to rounding near gimbal lock too; where the
// forward axis is exactly vertical (pitch ±90°) only yaw ∓ roll is defined and roll is 0.
[[nodiscard]] YawPitchRoll mpegFromWorldFromCamera(const Mat3d& R_wc);
// The angles of mpegFromWorldFromCamera() rounded to the fewest decimals that give back R_wc
// bit for bit, when some do: angles read from a file are written back as they were, and read
// again into the same matrix. Otherwise the unrounded angles.
[[nodiscard]] YawPitchRoll mpegAnglesOf(const Mat3d& R_wc);

struct OpenCvExtrinsics {
    Mat3d R;  // X_cam = R·X_world + t
    Vec3d t;
};
[[nodiscard]] OpenCvExtrinsics toOpenCv(const Camera& camera);
void setPoseFromOpenCv(Camera& camera, const OpenCvExtrinsics& extrinsics);
// K with integer pixel centres (cx = W/2 − 0.5 for a centred principal point).
[[nodiscard]] Mat3d toOpenCvK(const Camera& camera);
void setIntrinsicsFromOpenCvK(Camera& camera, const Mat3d& K);

[[nodiscard]] Mat4d toOpenGlCameraToWorld(const Camera& camera);
void setPoseFromOpenGl(Camera& camera, const Mat4d& camera_to_world);

}  // namespace odibr
