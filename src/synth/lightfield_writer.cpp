// Writing synthetic views as a light field that loadLightField reads back.

#include <algorithm>
#include <chrono>
#include <limits>

#include "odibr/atomic_file.h"
#include "odibr/camera_json.h"
#include "odibr/error.h"
#include "odibr/image_io.h"
#include "odibr/lightfield.h"
#include "odibr/synth.h"

namespace odibr {

namespace fs = std::filesystem;

SynthStats writeSyntheticViews(const std::vector<SynthScene>& frames,
                               const std::vector<Camera>& cameras, int samples, const fs::path& dir,
                               const std::string& content_name, bool truth_layers,
                               const std::vector<Pose>& poses) {
    if (samples < 1) throw Error("", "samples", std::to_string(samples), "expected >= 1");
    if (frames.empty()) throw Error(dir.string(), "frames", "0", "expected >= 1");
    if (!poses.empty() && poses.size() < frames.size()) {
        throw Error(dir.string(), "poses", std::to_string(poses.size()) + " poses",
                    "expected one per frame (" + std::to_string(frames.size()) + ")");
    }
    // Names become file names inside DIR (a camera file may hold any name).
    for (const Camera& camera : cameras) checkCameraFileName(dir, camera.name);
    const auto start = std::chrono::steady_clock::now();
    fs::create_directories(dir);
    SynthStats stats;
    stats.views = cameras.size();
    stats.frames = frames.size();
    // A video's files are image sequences, named as convert names them.
    const bool video = frames.size() > 1;
    const std::string pattern = video ? "_%04d" : "";
    double near = std::numeric_limits<double>::infinity(), far = 0;
    CameraList list;
    list.content_name = content_name;
    list.frames = int(frames.size());
    for (const Camera& camera : cameras) {
        CameraEntry entry;
        entry.camera = camera;
        entry.color_file = camera.name + "_color" + pattern + ".png";
        entry.depth_file = camera.name + "_depth" + pattern + ".exr";
        entry.depth_is_distance = camera.projection == Projection::Equirectangular;
        list.cameras.push_back(std::move(entry));
    }
    for (std::size_t k = 0; k < frames.size(); ++k) {
        const SynthScene& scene = frames[k];
        const auto file = [&](const std::string& name) { return dir / frameFileName(name, k); };
        for (CameraEntry& entry : list.cameras) {
            const Camera camera =
                poses.empty() ? entry.camera : cameraMovedBy(entry.camera, poses[k]);
            Image color, depth;
            renderView(scene, camera, samples, color, depth);
            for (float z : depth.pixels) {
                if (z > 0) {
                    near = std::min(near, double(z));
                    far = std::max(far, double(z));
                } else {
                    entry.has_invalid_depth = true;
                }
            }
            writeImageFile(file(entry.color_file), srgbEncoded(color), SampleType::Uint8);
            writeImageFile(file(entry.depth_file), depth, SampleType::Float);
            if (truth_layers) {
                Image virtual_depth, mirror_mask;
                renderMirrorTruth(scene, camera, virtual_depth, mirror_mask);
                writeImageFile(file(camera.name + "_virtual_depth" + pattern + ".exr"),
                               virtual_depth, SampleType::Float);
                writeImageFile(file(camera.name + "_mirror" + pattern + ".png"), mirror_mask,
                               SampleType::Uint8);
            }
        }
    }
    if (!(far > 0)) {
        throw Error(dir.string(), "scene", frames.front().name,
                    "no camera sees anything of the scene");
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

SynthStats writeSyntheticViews(const SynthScene& scene, const std::vector<Camera>& cameras,
                               int samples, const fs::path& dir, const std::string& content_name,
                               bool truth_layers) {
    return writeSyntheticViews(std::vector<SynthScene>{scene}, cameras, samples, dir, content_name,
                               truth_layers);
}

SynthLightFieldStats writeSyntheticLightField(const std::vector<SynthScene>& frames,
                                              const std::vector<Camera>& rig,
                                              const std::vector<Camera>& gt, int samples,
                                              const fs::path& dir, bool gt_truth_layers,
                                              const std::vector<Pose>& gt_poses) {
    SynthLightFieldStats stats;
    const std::string name = frames.empty() ? "" : frames.front().name;
    stats.rig = writeSyntheticViews(frames, rig, samples, dir, "odibr synth " + name);
    if (!gt.empty()) {
        stats.gt =
            writeSyntheticViews(frames, gt, samples, dir / "gt",
                                "odibr synth " + name + " ground truth", gt_truth_layers, gt_poses);
    }
    return stats;
}

SynthLightFieldStats writeSyntheticLightField(const SynthScene& scene,
                                              const std::vector<Camera>& rig,
                                              const std::vector<Camera>& gt, int samples,
                                              const fs::path& dir, bool gt_truth_layers) {
    return writeSyntheticLightField(std::vector<SynthScene>{scene}, rig, gt, samples, dir,
                                    gt_truth_layers);
}

void putInputFaults(const fs::path& dir, const InputFaults& faults) {
    validate(faults);
    const std::size_t frames =
        std::size_t(std::max(readCameraList(dir / "cameras.json").frames, 1));
    for (std::size_t k = 0; k < frames; ++k) {
        LightField lf = loadLightField(dir, {}, k);
        for (std::size_t i = 0; i < lf.views.size(); ++i) {
            View& view = lf.views[i];
            applyInputFaults(view, i, k, faults);
            writeImageFile(colorFileOf(dir, view.entry, k), srgbEncoded(view.color),
                           SampleType::Uint8);
            writeImageFile(depthFileOf(dir, view.entry, k), view.depth, SampleType::Float);
        }
    }
    writeTextAtomically(dir / kInputFaultsFile, inputFaultsJson(faults));
}

}  // namespace odibr
