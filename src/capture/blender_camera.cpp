// odibr's camera model in Cycles' terms (measured against Cycles' own rays by the Blender tests).

#include <cmath>
#include <nlohmann/json.hpp>

#include "odibr/blender_capture.h"
#include "odibr/error.h"

namespace odibr {

BlenderCamera blenderCameraOf(const Camera& camera) {
    BlenderCamera b;
    b.width = camera.width;
    b.height = camera.height;
    // Blender's camera axes in odibr's camera frame: x right (= x), y up (= −y), z back (= −z).
    Mat3d rotation = camera.R_wc;
    rotation.col(1) = -camera.R_wc.col(1);
    rotation.col(2) = -camera.R_wc.col(2);
    b.matrix_world.topLeftCorner<3, 3>() = rotation;
    b.matrix_world.topRightCorner<3, 1>() = camera.C;
    if (camera.projection == Projection::Equirectangular) {
        // A panorama looks down the camera's −Z; its longitude grows to the right.
        b.panorama = true;
        b.longitude_min = -radians(camera.hor_max_deg);
        b.longitude_max = -radians(camera.hor_min_deg);
        b.latitude_min = radians(camera.ver_min_deg);
        b.latitude_max = radians(camera.ver_max_deg);
        return b;
    }
    if (!camera.distortion.isZero()) {
        throw Error("", "camera '" + camera.name + "' Distortion", "",
                    "Blender's perspective camera has no lens distortion");
    }
    if (std::abs(camera.fx - camera.fy) > 1e-9 * camera.fx) {
        throw Error("", "camera '" + camera.name + "' Focal",
                    std::to_string(camera.fx) + ", " + std::to_string(camera.fy),
                    "Blender's cameras have square pixels (fx = fy)");
    }
    // Sensor fit horizontal: focal length and shift are in units of the image width.
    b.lens_mm = camera.fx * b.sensor_width_mm / camera.width;
    b.shift_x = (0.5 * camera.width - camera.cx) / camera.width;
    b.shift_y = (camera.cy - 0.5 * camera.height) / camera.width;
    return b;
}

std::string blenderCameraJson(const Camera& camera) {
    const BlenderCamera b = blenderCameraOf(camera);
    // Clipping that no scene reaches: Cycles honours the camera's clip distances.
    nlohmann::json j = {
        {"width", b.width}, {"height", b.height}, {"clip_start", 1e-4}, {"clip_end", 1e7}};
    std::vector<double> matrix;
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) matrix.push_back(b.matrix_world(r, c));
    }
    j["matrix_world"] = matrix;
    if (b.panorama) {
        j["type"] = "PANO";
        j["longitude_min"] = b.longitude_min;
        j["longitude_max"] = b.longitude_max;
        j["latitude_min"] = b.latitude_min;
        j["latitude_max"] = b.latitude_max;
    } else {
        j["type"] = "PERSP";
        j["sensor_width"] = b.sensor_width_mm;
        j["lens"] = b.lens_mm;
        j["shift_x"] = b.shift_x;
        j["shift_y"] = b.shift_y;
    }
    return j.dump();
}

}  // namespace odibr
