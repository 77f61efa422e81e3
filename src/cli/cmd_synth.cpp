// odibr synth --scene NAME --rig SPEC --res N --out DIR: renders an exact synthetic light
// field (colour and depth of every rig camera) and its ground-truth views in DIR/gt.

#include <cstdio>
#include <memory>

#include "commands.h"
#include "odibr/error.h"
#include "odibr/synth.h"
#include "options.h"

namespace odibr::cli {

namespace {

struct SynthArgs {
    std::string scene, rig, res, out, gt = "default", projection = "perspective";
    double fov = 90;
    int samples = 4;
    int threads = 0;
    bool truth_layers = false;
};

void printStats(const char* what, const SynthStats& s, const std::string& dir) {
    std::printf("  %-3s %4zu views in %7.3f s, depth %.4g-%.4g m -> %s\n", what, s.views, s.seconds,
                s.depth_near, s.depth_far, dir.c_str());
}

int runSynth(const SynthArgs& args) {
    const auto threads = limitThreads(args.threads);
    // Everything that can fail on bad input happens before OUT is touched.
    const SynthScene scene = makeScene(args.scene);
    if (args.samples < 1) {
        throw Error("", "--samples", std::to_string(args.samples), "expected >= 1");
    }
    CameraSettings settings = cameraSettingsOf(args.projection, args.res, args.fov);
    const RigSpec spec = parseRigSpec(args.rig, "--rig");
    const std::vector<Camera> rig = makeRig(spec, settings);
    const std::vector<Camera> gt = gtViews(args.gt, rig, settings, scene.focus);

    std::printf("scene %s, rig %s, %dx%d, %dx%d samples\n", scene.name.c_str(),
                rigSpecText(spec).c_str(), settings.width, settings.height, args.samples,
                args.samples);
    const SynthLightFieldStats stats =
        writeSyntheticLightField(scene, rig, gt, args.samples, args.out, args.truth_layers);
    printStats("rig", stats.rig, args.out);
    if (!gt.empty()) printStats("gt", stats.gt, args.out + "/gt");
    return 0;
}

}  // namespace

Subcommand addSynth(CLI::App& app) {
    auto* sub = app.add_subcommand("synth", "Render an exact synthetic light field with gt views");
    auto args = std::make_shared<SynthArgs>();
    sub->add_option("--scene", args->scene, "Scene: plane | room | mirror | deep | thin")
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
    sub->add_flag("--truth-layers", args->truth_layers,
                  "Also write each gt view's <Name>_virtual_depth.exr and <Name>_mirror.png");
    sub->add_option("--threads", args->threads, "Worker threads (0 = all cores)")
        ->capture_default_str();
    return {sub, [args]() { return runSynth(*args); }};
}

}  // namespace odibr::cli
