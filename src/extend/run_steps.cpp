#include <algorithm>

#include "extension_run.h"
#include "manifest.h"
#include "odibr/film.h"

namespace odibr {

namespace fs = std::filesystem;

PreparedRun prepareRun(const ExtendOptions& options, ExtendJob job) {
    PreparedRun run;
    run.job = std::move(job);
    fs::create_directories(options.out);
    claimJobFile(options.out, run.job);
    run.range = shardRange(options.shard, run.job.cameras.size());
    const std::set<std::string> finished =
        finishedViews(options.out, run.job.fingerprint, run.job.cameras);
    std::vector<std::string> names;
    for (std::size_t i = run.range.first; i < run.range.last; ++i) {
        const std::string& name = run.job.cameras[i].camera.name;
        if (finished.count(name)) {
            ++run.skipped;
        } else {
            run.pending.push_back(i);
            names.push_back(name);
        }
    }
    removeStaleTemporaries(options.out, names, manifestName(options.shard));
    return run;
}

void announce(const ExtendOptions& options, const PreparedRun& run) {
    if (!options.on_plan) return;
    const ExtendJob& job = run.job;
    ExtendPlan plan;
    plan.cameras = job.cameras.size();
    plan.points = job.cameras.size() / std::size_t(camerasPerPoint(options.cameras.projection));
    plan.assigned = run.range.last - run.range.first;
    plan.skipped = run.skipped;
    plan.range = run.range;
    plan.arrangement = job.covering.arrangement;
    plan.spacing = job.covering.spacing;
    plan.radius = job.radius;
    plan.radius_auto = !(options.render.blend.window.radius > 0);
    plan.centre = job.centre;
    const CameraEntry& first = job.cameras.front();
    ExtensionCameraSettings settings = options.cameras;
    settings.width = first.camera.width;
    settings.height = first.camera.height;
    plan.storage_bytes = estimatedStorageBytes(plan.points, settings);
    options.on_plan(plan);
}

RenderOptions renderOptionsOf(const ExtendOptions& options, const ExtendJob& job) {
    RenderOptions settings = options.render;
    settings.blend.window.radius = job.radius.radius;
    return settings;
}

std::vector<Camera> pendingCameras(const PreparedRun& run) {
    std::vector<Camera> cameras;
    cameras.reserve(run.pending.size());
    for (const std::size_t i : run.pending) cameras.push_back(run.job.cameras[i].camera);
    return cameras;
}

void renderAndWrite(const Renderer& renderer, const ExtendJob& job, std::size_t index,
                    const fs::path& dir) {
    const Camera& camera = job.cameras[index].camera;
    writeFilm(dir, camera.name, renderer.render(camera));
}

bool writeIfComplete(const fs::path& dir, const ExtendJob& job) {
    if (finishedViews(dir, job.fingerprint, job.cameras).size() != job.cameras.size()) return false;
    writeCameraList(dir / "cameras.json", extendedCameraList(job));
    return true;
}

}  // namespace odibr
