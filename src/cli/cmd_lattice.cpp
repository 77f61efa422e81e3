// odibr lattice --volume SPEC --max-dist D --out cameras.json: places extension cameras.

#include <cstdio>
#include <memory>

#include "commands.h"
#include "odibr/camera_json.h"
#include "odibr/extend.h"
#include "odibr/lattice.h"

namespace odibr::cli {

namespace {

struct LatticeArgs {
    std::string lattice = "bcc", volume, out, projection = "erp", res = "2048x1024";
    double max_dist = 0;
    int k = 1;
    double fov = 90;
    std::vector<double> centre = {0, 0, 0};
    std::vector<double> depth_range = {0.1, 100};
};

int runLattice(const LatticeArgs& args) {
    CoveringSpec spec;
    spec.lattice = parseLattice(args.lattice);
    spec.max_dist = args.max_dist;
    spec.k = args.k;
    const Volume volume =
        parseVolume(args.volume, Vec3d(args.centre[0], args.centre[1], args.centre[2]));
    ExtensionCameraSettings settings;
    settings.projection = parseExtensionProjection(args.projection);
    parseExtensionResolution(args.res, settings);
    settings.fov_deg = args.fov;
    settings.depth_near = args.depth_range[0];
    settings.depth_far = args.depth_range[1];

    const Covering covering = coverVolume(volume, spec);
    CameraList list;
    list.content_name =
        std::string(latticeName(spec.lattice)) + " extension cameras in " + volumeSpecText(volume);
    list.cameras = extensionCameras(covering.points, settings);
    if (!args.out.empty()) writeCameraList(args.out, list);

    std::printf(
        "%s, k = %d, max_dist %.4g m: %zu extension cameras (density x volume %.0f, "
        "%zu moved onto the surface), spacing %.4g m\n",
        covering.arrangement.c_str(), spec.k, spec.max_dist, covering.points.size(),
        covering.density * volume.measure(), covering.moved, covering.spacing);
    std::printf(
        "%s %dx%d%s: %zu images, estimated storage %s (8-bit RGB + float depth, "
        "uncompressed)%s%s\n",
        extensionProjectionName(settings.projection), settings.width, settings.height,
        settings.projection == ExtensionProjection::Cubemap ? " per face" : "", list.cameras.size(),
        storageText(estimatedStorageBytes(covering.points.size(), settings)).c_str(),
        args.out.empty() ? "" : " -> ", args.out.c_str());
    return 0;
}

}  // namespace

Subcommand addLattice(CLI::App& app) {
    auto* sub = app.add_subcommand(
        "lattice", "Place extension cameras so that every point of a volume has k within max_dist");
    auto args = std::make_shared<LatticeArgs>();
    sub->add_option("--volume", args->volume, "box:W,H,D (along X,Y,Z) | sphere:R | cylinder:R,H")
        ->required();
    sub->add_option("--max-dist", args->max_dist, "Largest distance to the k-th nearest camera (m)")
        ->required();
    sub->add_option("--lattice", args->lattice, "bcc | fcc | hcp | hex2d")->capture_default_str();
    sub->add_option("--k", args->k, "Cameras within max_dist of every point")
        ->capture_default_str();
    sub->add_option("--center", args->centre, "Volume centre X,Y,Z in metres (MPEG world axes)")
        ->expected(3)
        ->delimiter(',')
        ->capture_default_str();
    sub->add_option("--projection", args->projection, "erp | cubemap | perspective")
        ->capture_default_str();
    sub->add_option("--res", args->res, "WxH or N (erp: N x N/2; cubemap: face N x N)")
        ->capture_default_str();
    sub->add_option("--fov", args->fov, "Horizontal field of view in degrees (perspective)")
        ->capture_default_str();
    sub->add_option("--depth-range", args->depth_range, "Declared depth range NEAR,FAR in metres")
        ->expected(2)
        ->delimiter(',')
        ->capture_default_str();
    sub->add_option("--out", args->out, "Output MPEG cameras.json (omit to only count)");
    return {sub, [args]() { return runLattice(*args); }};
}

}  // namespace odibr::cli
