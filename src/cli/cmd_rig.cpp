// odibr rig SPEC --out cameras.json: writes a generated camera rig in the MPEG format.

#include <cstdio>
#include <memory>
#include <numeric>

#include "commands.h"
#include "odibr/camera_json.h"
#include "odibr/lightfield.h"
#include "odibr/rig.h"
#include "options.h"

namespace odibr::cli {

namespace {

struct RigArgs {
    std::vector<std::string> spec;  // "icosphere:2:0.4" or "icosphere 2 0.4"
    std::string out, res = "256", projection = "perspective", prefix = "v";
    double fov = 90;
    std::vector<double> depth_range = {0.1, 100};
    std::vector<double> centre = {0, 0, 0};
};

// The pairwise spacing statistic is quadratic; beyond this many cameras it is not worth it.
constexpr std::size_t kMaxSpacingCameras = 20000;

int runRig(const RigArgs& args) {
    const std::string text =
        std::accumulate(std::next(args.spec.begin()), args.spec.end(), args.spec.front(),
                        [](const std::string& a, const std::string& b) { return a + ":" + b; });
    const RigSpec spec = parseRigSpec(text, "SPEC");
    CameraSettings settings = cameraSettingsOf(args.projection, args.res, args.fov);
    settings.depth_near = args.depth_range[0];
    settings.depth_far = args.depth_range[1];
    const Vec3d centre(args.centre[0], args.centre[1], args.centre[2]);

    CameraList list;
    list.content_name = rigSpecText(spec);
    const std::vector<Camera> cameras = makeRig(spec, settings, centre, args.prefix);
    for (const Camera& camera : cameras) {
        CameraEntry entry;
        entry.camera = camera;
        list.cameras.push_back(entry);
    }
    // A rig this large is rarely meant (icosphere:9 has 655 362 cameras).
    constexpr std::size_t kLargeRig = 100000;
    if (cameras.size() > kLargeRig) {
        std::fprintf(stderr,
                     "odibr: warning: %zu cameras, a camera file of about %zu MB; a smaller "
                     "subdivision or count may be what was meant\n",
                     cameras.size(), cameras.size() * 600 / 1000000);
    }
    writeCameraList(args.out, list);
    std::printf("%s: %zu cameras", list.content_name.c_str(), cameras.size());
    if (cameras.size() <= kMaxSpacingCameras) {
        std::printf(", median neighbour spacing %.4f m", medianNeighbourSpacing(cameras));
    }
    std::printf(" -> %s\n", args.out.c_str());
    return 0;
}

}  // namespace

Subcommand addRig(CLI::App& app) {
    auto* sub =
        app.add_subcommand("rig", "Generate a camera rig (plane, cube, uvsphere, icosphere)");
    auto args = std::make_shared<RigArgs>();
    sub->add_option("SPEC", args->spec,
                    "Rig spec, e.g. icosphere:2:0.4, uvsphere:8:16:0.5:in, "
                    "plane:5:3:0.1:hex:curve=2, cube:3:1:round=0.2 (parts may also be given "
                    "as separate words)")
        ->required();
    sub->add_option("--out", args->out, "Output MPEG cameras.json")->required();
    sub->add_option("--res", args->res, "Resolution: N or WxH (erp N: Nx(N/2))")
        ->capture_default_str();
    sub->add_option("--fov", args->fov, "Horizontal field of view in degrees (perspective)")
        ->capture_default_str();
    sub->add_option("--projection", args->projection, "perspective | erp")->capture_default_str();
    sub->add_option("--depth-range", args->depth_range, "Declared depth range NEAR,FAR in metres")
        ->expected(2)
        ->delimiter(',')
        ->capture_default_str();
    sub->add_option("--center", args->centre, "Rig centre X,Y,Z in metres (MPEG world axes)")
        ->expected(3)
        ->delimiter(',')
        ->capture_default_str();
    sub->add_option("--prefix", args->prefix, "Camera name prefix")->capture_default_str();
    return {sub, [args]() { return runRig(*args); }};
}

}  // namespace odibr::cli
