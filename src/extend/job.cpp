#include "job.h"

#include "cluster/job_file.h"
#include "odibr/error.h"

namespace odibr {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const JobKind kExtendJob = {"odibr extend job 1", "extend", "extension job"};

json vec(const Vec3d& v) {
    return {v.x(), v.y(), v.z()};
}

}  // namespace

ExtendJob planJob(const ExtendOptions& options, const LightField& inputs) {
    ExtendJob job;
    const std::vector<Camera> input_cameras = inputs.cameras();
    Volume volume = options.volume;
    if (!options.centre_given) volume.centre = rigCentre(input_cameras);
    job.centre = volume.centre;

    ExtensionCameraSettings settings = options.cameras;
    if (!options.depth_range_given) {
        settings.depth_near = input_cameras.front().depth_near;
        settings.depth_far = input_cameras.front().depth_far;
        for (const Camera& c : input_cameras) {
            settings.depth_near = std::min(settings.depth_near, c.depth_near);
            settings.depth_far = std::max(settings.depth_far, c.depth_far);
        }
    }
    job.covering = coverVolume(volume, options.covering);
    job.cameras = extensionCameras(job.covering.points, settings);
    job.content_name = "extension of " + (inputs.content_name.empty() ? std::string("light field")
                                                                      : inputs.content_name);

    const DiskWindow& window = options.render.blend.window;
    if (window.radius > 0) {
        job.radius.radius = window.radius;
    } else {
        job.radius = chooseAutoRadius(input_cameras, camerasOf(job.cameras), window.falloff);
    }

    CameraList input_list;
    input_list.content_name = inputs.content_name;
    for (const View& v : inputs.views) input_list.cameras.push_back(v.entry);
    CameraList planned;
    planned.content_name = job.content_name;
    planned.cameras = job.cameras;

    json& d = job.definition;
    d["format"] = kExtendJob.format;
    d["input"] = inputRecord(input_list, options.light_field);
    d["volume"] = {{"shape", volumeSpecText(volume)}, {"centre", vec(volume.centre)}};
    d["covering"] = {{"lattice", latticeName(options.covering.lattice)},
                     {"max_dist", options.covering.max_dist},
                     {"k", options.covering.k},
                     {"arrangement", job.covering.arrangement},
                     {"spacing", job.covering.spacing}};
    d["projection"] = extensionProjectionName(settings.projection);
    d["resolution"] = {settings.width, settings.height};
    if (settings.projection == ExtensionProjection::Perspective) d["fov"] = settings.fov_deg;
    d["render"] = {{"falloff", falloffName(window.falloff)},
                   {"radius", job.radius.radius},
                   {"radius_auto", !(window.radius > 0)},
                   {"zband", options.render.blend.zband},
                   {"edge_samples", options.render.edge_samples_per_axis},
                   {"edge_subdivision", options.render.edge_subdivision},
                   {"exact", options.render.exact},
                   {"depth_repair", depthRepairName(options.render.depth_repair.mode)}};
    d["cameras"] = json::parse(cameraListText(planned));
    job.fingerprint = fnv1a(d.dump());
    return job;
}

void claimJobFile(const fs::path& dir, const ExtendJob& job) {
    claimJobFile(dir / kJobFile, job.definition, kExtendJob);
}

ExtendJob readJobFile(const fs::path& dir) {
    const fs::path file = dir / kJobFile;
    ExtendJob job;
    job.definition = readJobFile(file, kExtendJob);
    const json& d = job.definition;
    if (!d.contains("cameras")) throw Error(file.string(), "cameras", "", "missing");
    const CameraList list = parseCameraList(d.at("cameras").dump(), file.string());
    job.cameras = list.cameras;
    job.content_name = list.content_name;
    job.fingerprint = fnv1a(d.dump());
    return job;
}

CameraList extendedCameraList(const ExtendJob& job) {
    CameraList list;
    list.content_name = job.content_name;
    list.cameras = job.cameras;
    return list;
}

}  // namespace odibr
