#include "nerf_import.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "odibr/camera_json.h"
#include "odibr/error.h"
#include "odibr/image_io.h"

namespace odibr::cli {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

double numberAt(const json& object, const char* key, const std::string& file,
                const std::string& where) {
    if (!object.contains(key) || !object.at(key).is_number()) {
        throw Error(file, where + key, object.contains(key) ? object.at(key).dump() : "",
                    "expected a number");
    }
    return object.at(key).get<double>();
}

// A frame's file: as written, else with ".png" added (the NeRF synthetic sets omit it).
fs::path frameFile(const fs::path& dir, const std::string& name, const std::string& file,
                   const std::string& field) {
    const fs::path as_written = dir / name;
    if (fs::exists(as_written)) return as_written;
    if (fs::path(name).extension().empty() && fs::exists(dir / (name + ".png"))) {
        return dir / (name + ".png");
    }
    throw Error(file, field, name, "no such file");
}

}  // namespace

std::optional<fs::path> transformsFileOf(const fs::path& source) {
    if (fs::is_directory(source)) {
        if (fs::exists(source / "cameras.json")) return std::nullopt;
        for (const char* name : {"transforms.json", "transforms_train.json"}) {
            if (fs::exists(source / name)) return source / name;
        }
        return std::nullopt;
    }
    if (source.extension() != ".json" || !fs::is_regular_file(source)) return std::nullopt;
    std::ifstream in(source);
    const json root = json::parse(in, nullptr, false);
    if (root.is_discarded() || !root.is_object()) return std::nullopt;
    if (root.contains("frames") && !root.contains("cameras")) return source;
    return std::nullopt;
}

std::size_t importTransforms(const fs::path& transforms, const fs::path& out) {
    const std::string file = transforms.string();
    std::ifstream in(transforms);
    if (!in) throw Error(file, "", "", "cannot read file");
    json root;
    try {
        root = json::parse(in);
    } catch (const json::exception& e) {
        throw Error(file, "", "", std::string("not valid JSON: ") + e.what());
    }
    if (!root.contains("frames") || !root.at("frames").is_array() || root.at("frames").empty()) {
        throw Error(file, "frames", "", "expected a non-empty array");
    }
    const fs::path dir = transforms.parent_path();
    fs::create_directories(out);
    CameraList list;
    list.content_name = "imported from " + transforms.filename().string();
    const json& frames = root.at("frames");
    for (std::size_t i = 0; i < frames.size(); ++i) {
        const json& frame = frames[i];
        const std::string where = "frames[" + std::to_string(i) + "] ";
        // Per-frame intrinsics override the shared ones.
        const auto value = [&](const char* key) -> std::optional<double> {
            if (frame.contains(key)) return numberAt(frame, key, file, where);
            if (root.contains(key)) return numberAt(root, key, file, "");
            return std::nullopt;
        };
        if (!frame.contains("file_path") || !frame.at("file_path").is_string()) {
            throw Error(file, where + "file_path", "", "expected a string");
        }
        if (!frame.contains("depth_file_path") || !frame.at("depth_file_path").is_string()) {
            throw Error(file, where + "depth_file_path", "",
                        "missing: every view needs a depth map (metres, planar)");
        }
        const fs::path colour =
            frameFile(dir, frame.at("file_path").get<std::string>(), file, where + "file_path");
        const fs::path depth = frameFile(dir, frame.at("depth_file_path").get<std::string>(), file,
                                         where + "depth_file_path");
        const StoredImage depth_image = readImageFile(depth, where + "depth");
        const int w = int(value("w").value_or(depth_image.image.width));
        const int h = int(value("h").value_or(depth_image.image.height));

        CameraEntry entry;
        Camera& cam = entry.camera;
        cam.name = "v" + std::to_string(1000 + i).substr(1);
        cam.width = w, cam.height = h;
        if (const auto fl_x = value("fl_x")) {
            cam.fx = *fl_x;
            cam.fy = value("fl_y").value_or(*fl_x);
        } else if (const auto angle = value("camera_angle_x")) {
            cam.fx = 0.5 * w / std::tan(0.5 * *angle);
            const auto angle_y = value("camera_angle_y");
            cam.fy = angle_y ? 0.5 * h / std::tan(0.5 * *angle_y) : cam.fx;
        } else {
            throw Error(file, where + "fl_x", "", "expected fl_x or camera_angle_x");
        }
        cam.cx = value("cx").value_or(0.5 * w);
        cam.cy = value("cy").value_or(0.5 * h);
        // transform_matrix: camera to world, OpenGL camera axes (x right, y up, z backward).
        const json& m = frame.contains("transform_matrix") ? frame.at("transform_matrix") : json();
        if (!m.is_array() || m.size() < 3) {
            throw Error(file, where + "transform_matrix", m.dump(), "expected a 4 x 4 matrix");
        }
        Mat3d gl;
        for (int r = 0; r < 3; ++r) {
            if (!m[r].is_array() || m[r].size() < 4) {
                throw Error(file, where + "transform_matrix", m.dump(), "expected a 4 x 4 matrix");
            }
            for (int c = 0; c < 4; ++c) {
                if (!m[r][c].is_number()) {
                    throw Error(file, where + "transform_matrix", m.dump(), "expected numbers");
                }
                const double v = m[r][c].get<double>();
                if (c < 3)
                    gl(r, c) = v;
                else
                    cam.C[r] = v;
            }
        }
        // OpenCV axes: y down and z forward are OpenGL's y and z turned round.
        cam.R_wc.col(0) = gl.col(0);
        cam.R_wc.col(1) = -gl.col(1);
        cam.R_wc.col(2) = -gl.col(2);
        // Depth_range: the depths the map holds, with a margin.
        double near = std::numeric_limits<double>::infinity(), far = 0;
        for (const float z : depth_image.image.pixels) {
            if (z > 0 && std::isfinite(z))
                near = std::min(near, double(z)), far = std::max(far, double(z));
        }
        if (!(far > 0)) throw Error(depth.string(), where + "depth", "", "holds no valid depth");
        cam.depth_near = 0.9 * near;
        cam.depth_far = 1.1 * far;
        entry.color_file = cam.name + "_color" + colour.extension().string();
        entry.depth_file = cam.name + "_depth" + depth.extension().string();
        fs::copy_file(colour, out / entry.color_file, fs::copy_options::overwrite_existing);
        fs::copy_file(depth, out / entry.depth_file, fs::copy_options::overwrite_existing);
        list.cameras.push_back(entry);
    }
    // Last, so that a folder without cameras.json is visibly incomplete.
    writeCameraList(out / "cameras.json", list);
    return list.cameras.size();
}

}  // namespace odibr::cli
