// odibr synth --scene NAME --rig SPEC --res N --out DIR [--frames N]: renders an exact synthetic
// light field (colour and depth of every rig camera) and its ground-truth views in DIR/gt, with
// --frames a video light field of the scene's first N frames.

#include <cstdio>
#include <memory>

#include "commands.h"
#include "odibr/error.h"
#include "odibr/synth.h"
#include "options.h"

namespace odibr::cli {

namespace {

struct SynthArgs {
    std::string scene, rig, res, out, gt = "default", projection = "perspective", poses;
    double fov = 90;
    int samples = 4;
    int frames = 1;
    int threads = 0;
    bool truth_layers = false;
    InputFaults faults;  // put into the rig's inputs, not the ground truth
};

void printStats(const char* what, const SynthStats& s, const std::string& dir) {
    std::printf("  %-3s %4zu views", what, s.views);
    if (s.frames > 1) std::printf(" x %zu frames", s.frames);
    std::printf(" in %7.3f s, depth %.4g-%.4g m -> %s\n", s.seconds, s.depth_near, s.depth_far,
                dir.c_str());
}

int runSynth(const SynthArgs& args) {
    const auto threads = limitThreads(args.threads);
    // Everything that can fail on bad input happens before OUT is touched.
    if (args.frames < 1) {
        throw Error("", "--frames", std::to_string(args.frames), "expected >= 1");
    }
    std::vector<SynthScene> frames;
    for (int k = 0; k < args.frames; ++k) frames.push_back(makeScene(args.scene, std::size_t(k)));
    const SynthScene& scene = frames.front();
    if (args.samples < 1) {
        throw Error("", "--samples", std::to_string(args.samples), "expected >= 1");
    }
    CameraSettings settings = cameraSettingsOf(args.projection, args.res, args.fov);
    const RigSpec spec = parseRigSpec(args.rig, "--rig");
    const std::vector<Camera> rig = makeRig(spec, settings);
    const std::vector<Camera> gt = gtViews(args.gt, rig, settings, scene.focus);
    const std::vector<Pose> poses =
        args.poses.empty() ? std::vector<Pose>{} : readPoseTrace(args.poses);
    if (!poses.empty() && poses.size() < frames.size()) {
        throw Error(args.poses, "poses", std::to_string(poses.size()),
                    "expected one per frame (--frames " + std::to_string(args.frames) + ")");
    }

    std::printf("scene %s, rig %s, %dx%d, %dx%d samples", scene.name.c_str(),
                rigSpecText(spec).c_str(), settings.width, settings.height, args.samples,
                args.samples);
    if (args.frames > 1) std::printf(", %d frames", args.frames);
    std::printf("\n");
    validate(args.faults);
    const SynthLightFieldStats stats =
        writeSyntheticLightField(frames, rig, gt, args.samples, args.out, args.truth_layers, poses);
    if (args.faults.any()) putInputFaults(args.out, args.faults);
    printStats("rig", stats.rig, args.out);
    if (args.faults.any()) {
        std::printf("  input faults (ground truth exact) -> %s/%s\n", args.out.c_str(),
                    kInputFaultsFile);
    }
    if (!gt.empty()) printStats("gt", stats.gt, args.out + "/gt");
    return 0;
}

}  // namespace

Subcommand addSynth(CLI::App& app) {
    auto* sub = app.add_subcommand("synth", "Render an exact synthetic light field with gt views");
    auto args = std::make_shared<SynthArgs>();
    sub->add_option("--scene", args->scene, "Scene: plane | room | mirror | deep | thin | moving")
        ->required();
    sub->add_option("--rig", args->rig, "Rig spec, e.g. icosphere:2:0.4 (see odibr rig)")
        ->required();
    sub->add_option("--res", args->res, "Resolution: N or WxH (erp N: Nx(N/2))")->required();
    sub->add_option("--out", args->out, "Output light field folder (gt views in OUT/gt)")
        ->required();
    sub->add_option("--fov", args->fov, "Horizontal field of view in degrees (perspective)")
        ->capture_default_str();
    sub->add_option("--projection", args->projection, "perspective | erp (rig and gt views)")
        ->capture_default_str();
    sub->add_option("--samples", args->samples, "Colour samples per pixel and axis (S x S)")
        ->capture_default_str();
    sub->add_option("--gt", args->gt,
                    "GT views: default (= centre+rings, +facing with a focus) | centre | rings | "
                    "facing | none | FILE.json | RIG SPEC, joined by +")
        ->capture_default_str();
    sub->add_option("--frames", args->frames,
                    "Frames: more than 1 writes a video light field (image sequences)")
        ->capture_default_str();
    sub->add_option("--poses", args->poses,
                    "Pose trace (X,Y,Z,Yaw,Pitch,Roll per line): frame k of the gt views moved "
                    "by line k, as render --poses moves its views");
    addInputFaultOptions(*sub, args->faults);
    sub->add_flag("--truth-layers", args->truth_layers,
                  "Also write each gt view's <Name>_virtual_depth.exr and <Name>_mirror.png");
    sub->add_option("--threads", args->threads, "Worker threads (0 = all cores)")
        ->capture_default_str();
    return {sub, [args]() { return runSynth(*args); }};
}

}  // namespace odibr::cli
