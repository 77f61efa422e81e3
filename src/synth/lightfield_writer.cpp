// Writing synthetic views as a light field that loadLightField reads back.

#include <algorithm>
#include <chrono>
#include <limits>

#include "odibr/camera_json.h"
#include "odibr/error.h"
#include "odibr/image_io.h"
#include "odibr/synth.h"

namespace odibr {

namespace fs = std::filesystem;

SynthStats writeSyntheticViews(const SynthScene& scene, const std::vector<Camera>& cameras,
                               int samples, const fs::path& dir, const std::string& content_name,
                               bool truth_layers) {
    if (samples < 1) throw Error("", "samples", std::to_string(samples), "expected >= 1");
    for (const Camera& camera : cameras) {
        // Names become file names inside DIR (a camera file may hold any name).
        const fs::path name(camera.name);
        if (camera.name.empty() || name.has_parent_path() || camera.name == "." ||
            camera.name == ".." || camera.name.find('\\') != std::string::npos) {
            throw Error(dir.string(), "camera name", camera.name, "not a plain file name");
        }
    }
    const auto start = std::chrono::steady_clock::now();
    fs::create_directories(dir);
    SynthStats stats;
    stats.views = cameras.size();
    double near = std::numeric_limits<double>::infinity(), far = 0;
    CameraList list;
    list.content_name = content_name;
    for (const Camera& camera : cameras) {
        Image color, depth;
        renderView(scene, camera, samples, color, depth);
        CameraEntry entry;
        entry.camera = camera;
        entry.color_file = camera.name + "_color.png";
        entry.depth_file = camera.name + "_depth.exr";
        entry.depth_is_distance = camera.projection == Projection::Equirectangular;
        for (float z : depth.pixels) {
            if (z > 0) {
                near = std::min(near, double(z));
                far = std::max(far, double(z));
            } else {
                entry.has_invalid_depth = true;
            }
        }
        writeImageFile(dir / entry.color_file, srgbEncoded(color), SampleType::Uint8);
        writeImageFile(dir / entry.depth_file, depth, SampleType::Float);
        if (truth_layers) {
            Image virtual_depth, mirror_mask;
            renderMirrorTruth(scene, camera, virtual_depth, mirror_mask);
            writeImageFile(dir / (camera.name + "_virtual_depth.exr"), virtual_depth,
                           SampleType::Float);
            writeImageFile(dir / (camera.name + "_mirror.png"), mirror_mask, SampleType::Uint8);
        }
        list.cameras.push_back(std::move(entry));
    }
    if (!(far > 0)) {
        throw Error(dir.string(), "scene", scene.name, "no camera sees anything of the scene");
    }
    // The MPEG format needs near < far even when every pixel sees the same depth.
    if (!(near < far)) far = near * (1 + 1e-6);
    for (CameraEntry& entry : list.cameras) {
        entry.camera.depth_near = near;
        entry.camera.depth_far = far;
    }
    // Written last, so a folder with cameras.json holds every view.
    writeCameraList(dir / "cameras.json", list);
    stats.depth_near = near;
    stats.depth_far = far;
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return stats;
}

SynthLightFieldStats writeSyntheticLightField(const SynthScene& scene,
                                              const std::vector<Camera>& rig,
                                              const std::vector<Camera>& gt, int samples,
                                              const fs::path& dir, bool gt_truth_layers) {
    SynthLightFieldStats stats;
    stats.rig = writeSyntheticViews(scene, rig, samples, dir, "odibr synth " + scene.name);
    if (!gt.empty()) {
        stats.gt =
            writeSyntheticViews(scene, gt, samples, dir / "gt",
                                "odibr synth " + scene.name + " ground truth", gt_truth_layers);
    }
    return stats;
}

}  // namespace odibr
