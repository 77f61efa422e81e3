#include "job.h"

#include "cluster/job_file.h"
#include "odibr/error.h"
#include "odibr/lightfield.h"
#include "odibr/play.h"

namespace odibr {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const JobKind kRenderJob = {"odibr render job 1", "render", "render job"};

std::string listJson(const std::vector<CameraEntry>& cameras, const std::string& content_name) {
    CameraList list;
    list.content_name = content_name;
    list.cameras = cameras;
    return cameraListText(list);
}

json posesJson(const std::vector<Pose>& poses) {
    json out = json::array();
    for (const Pose& p : poses) {
        out.push_back({p.position.x(), p.position.y(), p.position.z(), p.angles.yaw_deg,
                       p.angles.pitch_deg, p.angles.roll_deg});
    }
    return out;
}

std::vector<Pose> posesOf(const json& values) {
    std::vector<Pose> poses;
    for (const json& v : values) {
        Pose p;
        p.position = Vec3d(v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>());
        p.angles = {v.at(3).get<double>(), v.at(4).get<double>(), v.at(5).get<double>()};
        poses.push_back(p);
    }
    return poses;
}

// Every setting that shapes the pixels (the thread count and memory budget do not).
json renderSettings(const RenderOptions& o) {
    return {{"method", methodName(o.method)},
            {"falloff", falloffName(o.blend.window.falloff)},
            {"radius", o.blend.window.radius},
            {"zband", o.blend.zband},
            {"edge_threshold", o.surfels.edge_threshold},
            {"max_stretch", o.surfels.max_stretch},
            {"tile_size", o.tile_size},
            {"edge_samples", o.edge_samples_per_axis},
            {"edge_subdivision", o.edge_subdivision},
            {"exact", o.exact},
            {"rounding", roundingName(o.rounding)},
            {"inpaint", inpaintName(o.inpaint)},
            {"fix_edges", o.fix_edges},
            {"depth_repair", depthRepairName(o.depth_repair.mode)},
            {"view_dependent", viewDependentName(o.view_dependent)},
            {"layers", o.layers.string()}};
}

}  // namespace

std::size_t PlannedRenderJob::partCount() const {
    return frameCount() * views.size() * std::size_t(tiles.count());
}

PartId PlannedRenderJob::part(std::size_t index) const {
    const std::size_t tiles_per_view = std::size_t(tiles.count());
    PartId id;
    id.tile = int(index % tiles_per_view);
    id.view = index / tiles_per_view % views.size();
    id.frame = index / tiles_per_view / views.size();
    return id;
}

std::string PlannedRenderJob::partName(std::size_t index) const {
    const PartId id = part(index);
    std::string name = views[id.view].camera.name;
    if (frames.count > 0) name += frameFileName(kFilmFramePattern, id.frame);
    if (!tiles.whole()) {
        name += "_r" + std::to_string(id.tile / tiles.cols) + "c" +
                std::to_string(id.tile % tiles.cols);
    }
    return name;
}

fs::path PlannedRenderJob::partFile(const fs::path& dir, std::size_t index) const {
    return dir / kPartsFolder / (partName(index) + ".exr");
}

fs::path PlannedRenderJob::partReportFile(const fs::path& dir, std::size_t index) const {
    return dir / kPartsFolder / (partName(index) + ".json");
}

std::vector<Camera> PlannedRenderJob::viewsOfFrame(std::size_t frame) const {
    std::vector<Camera> moved = camerasOf(views);
    if (!poses.empty()) {
        for (Camera& view : moved) view = cameraMovedBy(view, poses[frame]);
    }
    return moved;
}

PlannedRenderJob planRenderJob(const RenderJob& request, const RenderOptions& options) {
    validate(options);
    const FolderRender& folder = request.folder;
    if (folder.disk_pattern) {
        throw Error("", "disk_pattern", "on",
                    "not written by a render in parts (shards, tiles, MPI ranks)");
    }
    if (folder.views.empty()) throw Error("", "views", "", "no views to render");
    PlannedRenderJob job;
    job.views = folder.views;
    job.frames = folder.frames;
    job.tiles = request.tiles;
    job.poses = posesOfFrames(folder.poses, folder.frames);
    for (const CameraEntry& view : job.views) {
        (void)tileRect(job.tiles, view.camera.width, view.camera.height, 0);
    }
    job.inpaint = options.inpaint;
    const CameraList inputs = readLightFieldCameras(folder.light_field, folder.inputs);
    job.layout.frames = job.frames.count;
    job.layout.yuv = folder.yuv_output;
    if (!inputs.cameras.empty()) job.layout.yuv_like = inputs.cameras.front();
    job.layout.content_name = inputs.content_name;
    requireDistinctOutputFiles(job.views, job.layout);

    json& d = job.definition;
    d["format"] = kRenderJob.format;
    d["input"] = inputRecord(inputs, folder.light_field);
    d["frames"] = {{"start", job.frames.start}, {"count", job.frames.count}};
    d["tiles"] = {job.tiles.rows, job.tiles.cols};
    d["poses"] = posesJson(job.poses);
    d["render"] = renderSettings(options);
    d["output"] = {{"yuv", job.layout.yuv},
                   {"like", json::parse(listJson({job.layout.yuv_like}, inputs.content_name))}};
    // The views as the output's cameras.json names them; a merge reads them back from it.
    job.cameras_json = cameraListText(outputCameraList(job.views, job.layout));
    d["output"]["cameras_json"] = job.cameras_json;
    return job;
}

void claimRenderJob(const fs::path& dir, const PlannedRenderJob& job) {
    claimJobFile(dir / kRenderJobFile, job.definition, kRenderJob);
}

PlannedRenderJob readRenderJob(const fs::path& dir) {
    const fs::path file = dir / kRenderJobFile;
    PlannedRenderJob job;
    job.definition = readJobFile(file, kRenderJob);
    const json& d = job.definition;
    try {
        job.frames.start = d.at("frames").at("start").get<std::size_t>();
        job.frames.count = d.at("frames").at("count").get<std::size_t>();
        job.tiles.rows = d.at("tiles").at(0).get<int>();
        job.tiles.cols = d.at("tiles").at(1).get<int>();
        job.poses = posesOf(d.at("poses"));
        const std::string inpaint = d.at("render").at("inpaint").get<std::string>();
        job.inpaint = inpaintFromName(inpaint).value_or(Inpaint::None);
        const CameraList like = parseCameraList(d.at("output").at("like").dump(), file.string());
        job.layout.frames = job.frames.count;
        job.layout.yuv = d.at("output").at("yuv").get<bool>();
        if (!like.cameras.empty()) job.layout.yuv_like = like.cameras.front();
        job.layout.content_name = like.content_name;
        job.cameras_json = d.at("output").at("cameras_json").get<std::string>();
        job.views = parseCameraList(job.cameras_json, file.string()).cameras;
    } catch (const json::exception& e) {
        throw Error(file.string(), "", "",
                    std::string("not a job file of odibr render: ") + e.what());
    }
    return job;
}

}  // namespace odibr
