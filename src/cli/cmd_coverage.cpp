// odibr coverage LIGHTFIELD_OR_RIG --volume SPEC: how much of every view the rig's disk
// windows cover through a volume, and the rig's usable 6-DoF volume for a radius.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "commands.h"
#include "odibr/atomic_file.h"
#include "odibr/coverage.h"
#include "odibr/error.h"
#include "odibr/lightfield.h"
#include "odibr/rig.h"
#include "options.h"

namespace odibr::cli {

namespace {

struct CoverageArgs {
    std::string source, volume, csv, radius = "auto", falloff = "gaussian";
    std::vector<double> centre;
    int samples = 1000, directions = 1024;
    // For a rig spec: the camera model.
    std::string projection = "perspective", res = "256";
    double fov = 90;
};

// The cameras of a light field folder, a cameras.json, or a rig spec.
std::vector<Camera> sourceCameras(const CoverageArgs& args) {
    if (std::filesystem::exists(args.source)) {
        std::vector<Camera> cameras;
        for (const CameraEntry& e : readCameraList(cameraFileOf(args.source)).cameras) {
            cameras.push_back(e.camera);
        }
        return cameras;
    }
    const RigSpec spec = parseRigSpec(args.source, "LIGHTFIELD_OR_RIG");
    const CameraSettings settings = cameraSettingsOf(args.projection, args.res, args.fov);
    return makeRig(spec, settings);
}

int runCoverage(const CoverageArgs& args) {
    if (args.samples < 1)
        throw Error("", "--samples", std::to_string(args.samples), "expected >= 1");
    if (args.directions < 16) {
        throw Error("", "--directions", std::to_string(args.directions), "expected >= 16");
    }
    const std::vector<Camera> cameras = sourceCameras(args);
    DiskWindow window;
    window.falloff = parseFalloff(args.falloff);
    window.radius = parseRadius(args.radius);
    const bool automatic = window.radius == 0;
    if (automatic)
        window.radius = baseRadiusFactor(window.falloff) * medianNeighbourSpacing(cameras);
    if (!(window.radius > 0)) {
        throw Error(args.source, "--radius", "auto",
                    "a single camera has no spacing; give a radius");
    }
    const Vec3d rig_centre = rigCentre(cameras);
    const Vec3d centre =
        args.centre.empty() ? rig_centre : Vec3d(args.centre[0], args.centre[1], args.centre[2]);
    const Volume volume = parseVolume(args.volume, centre);

    const CoverageProbe probe(cameras, window, args.directions);
    const CoverageReport report = measureCoverage(probe, volume, rig_centre, args.samples);
    if (!args.csv.empty()) {
        std::ostringstream csv;
        csv.precision(9);
        csv << "x,y,z,covered\n";
        for (std::size_t i = 0; i < report.positions.size(); ++i) {
            const Vec3d& p = report.positions[i];
            csv << p.x() << ',' << p.y() << ',' << p.z() << ',' << report.fractions[i] << '\n';
        }
        writeTextAtomically(args.csv, csv.str());
    }
    std::printf(
        "%zu cameras, %s fall-off, radius %.4f m%s; %d directions, %.1f %% seen by some "
        "camera\n",
        cameras.size(), falloffName(window.falloff), window.radius, automatic ? " (auto base)" : "",
        args.directions, 100 * report.seen);
    std::printf(
        "%s: %d positions, covered %.3f %% of seen rays on average, %.3f %% at worst, "
        "%zu positions (%.1f %%) fully covered\n",
        volumeSpecText(volume).c_str(), args.samples, 100 * report.mean, 100 * report.min,
        report.full, 100.0 * double(report.full) / args.samples);
    // At the search's limit a size is only a lower bound: the coverage may reach farther.
    const auto atLeast = [](bool at_limit) { return at_limit ? "at least " : ""; };
    std::printf(
        "full coverage around the rig centre: sphere of radius %s%.4f m, cube of half edge "
        "%s%.4f m (steps of %.4f m%s)%s%s\n",
        atLeast(report.sphere_at_limit), report.sphere_radius, atLeast(report.cube_at_limit),
        report.cube_half_edge, report.step,
        report.sphere_at_limit || report.cube_at_limit
            ? "; searched out to the volume's farthest corner"
            : "",
        args.csv.empty() ? "" : " -> ", args.csv.c_str());
    return 0;
}

}  // namespace

Subcommand addCoverage(CLI::App& app) {
    auto* sub = app.add_subcommand(
        "coverage", "Fraction of view rays the rig's disk windows cover through a volume");
    auto args = std::make_shared<CoverageArgs>();
    sub->add_option("LIGHTFIELD_OR_RIG", args->source,
                    "Light field folder, cameras.json, or a rig spec such as icosphere:2:0.4")
        ->required();
    sub->add_option("--volume", args->volume, "box:W,H,D | sphere:R | cylinder:R,H")->required();
    sub->add_option("--center", args->centre, "Volume centre X,Y,Z (default: the rig centre)")
        ->expected(3)
        ->delimiter(',');
    sub->add_option("--radius", args->radius, "Disk radius: auto | metres")->capture_default_str();
    sub->add_option("--falloff", args->falloff, "Disk fall-off: gaussian | linear")
        ->capture_default_str();
    sub->add_option("--samples", args->samples, "Positions sampled in the volume")
        ->capture_default_str();
    sub->add_option("--directions", args->directions, "Ray directions per position")
        ->capture_default_str();
    sub->add_option("--csv", args->csv, "Per-position CSV: x,y,z,covered");
    sub->add_option("--projection", args->projection, "Rig spec cameras: perspective | erp")
        ->capture_default_str();
    sub->add_option("--res", args->res, "Rig spec cameras: N or WxH")->capture_default_str();
    sub->add_option("--fov", args->fov, "Rig spec cameras: horizontal field of view in degrees")
        ->capture_default_str();
    return {sub, [args]() { return runCoverage(*args); }};
}

}  // namespace odibr::cli
