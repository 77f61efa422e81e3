#pragma once
// A NeRF / instant-ngp transforms.json as an odibr light field: per frame, the camera from
// transform_matrix (camera to world, OpenGL camera axes: x right, y up, z backward; odibr's are
// OpenCV's: y down, z forward, so the y and z columns change sign) and the intrinsics from
// fl_x/fl_y/cx/cy or camera_angle_x (per frame or shared), its image and its depth map
// (depth_file_path: float metres, planar along the camera's axis) copied beside an MPEG
// cameras.json. Positions stay in the file's world frame.

#include <cstddef>
#include <filesystem>
#include <optional>

namespace odibr::cli {

// Throws odibr::Error naming the file, field and value on bad input; returns the number of
// cameras imported.
std::size_t importTransforms(const std::filesystem::path& transforms,
                             const std::filesystem::path& out);

// The transforms file `source` names: itself when it is a JSON file with "frames" and no
// "cameras" (whatever its name, e.g. transforms_train.json), or, for a folder without
// cameras.json, its transforms.json or else transforms_train.json; nothing otherwise.
[[nodiscard]] std::optional<std::filesystem::path> transformsFileOf(
    const std::filesystem::path& source);

}  // namespace odibr::cli
