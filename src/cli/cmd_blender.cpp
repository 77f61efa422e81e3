// odibr blender SCENE.blend --out DIR (--rig SPEC | --cameras FILE): renders a light field and its
// ground-truth views with Blender's Cycles (blender_capture.h), resumable and in shards.

#include <cmath>
#include <cstdio>
#include <memory>

#include "commands.h"
#include "odibr/blender_capture.h"
#include "odibr/camera_json.h"
#include "odibr/error.h"
#include "odibr/synth.h"
#include "options.h"

namespace odibr::cli {

namespace {

struct BlenderArgs {
    std::string scene, out, rig, cameras, res = "256", projection = "perspective", gt = "none";
    std::string frames, shard, color = "png", background = "invalid";
    std::vector<double> centre = {0, 0, 0};
    double fov = 90;
    BlenderCaptureOptions options;
};

std::string clock(double seconds) {
    const long s = std::lround(seconds);
    char text[32];
    std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
    return text;
}

// "START:COUNT" in Blender's frame numbers; "" is the scene's current frame alone.
void parseBlenderFrames(const std::string& text, BlenderCaptureOptions& o) {
    if (text.empty()) return;
    int start = 0, count = 0;
    char tail = 0;
    if (std::sscanf(text.c_str(), "%d:%d%c", &start, &count, &tail) != 2 || count < 1) {
        throw Error("", "--frames", text, "expected START:COUNT (Blender frames, COUNT >= 1)");
    }
    o.frame_start = start;
    o.frames = count;
}

int runBlender(BlenderArgs& args) {
    BlenderCaptureOptions& o = args.options;
    o.scene = args.scene;
    o.out = args.out;
    if (args.color != "png" && args.color != "exr") {
        throw Error("", "--color", args.color, "expected png (16-bit sRGB) or exr (linear float)");
    }
    o.color = args.color == "exr" ? CaptureColor::Exr : CaptureColor::Png16;
    if (args.background != "invalid") {
        const auto distance = positiveNumber(args.background);
        if (!distance) {
            throw Error("", "--background", args.background,
                        "expected invalid or a distance in metres (> 0)");
        }
        o.background_depth = *distance;
    }
    parseBlenderFrames(args.frames, o);
    o.shard = parseShard(args.shard);
    const CameraSettings settings = cameraSettingsOf(args.projection, args.res, args.fov);
    if (!args.cameras.empty()) {
        o.rig = camerasOf(readCameraList(args.cameras).cameras);
    } else {
        const Vec3d centre(args.centre[0], args.centre[1], args.centre[2]);
        o.rig = makeRig(parseRigSpec(args.rig, "--rig"), settings, centre);
    }
    o.gt = gtViews(args.gt, o.rig, settings);

    std::printf("scene %s: %zu cameras", o.scene.filename().c_str(), o.rig.size());
    if (!o.gt.empty()) std::printf(" + %zu gt views", o.gt.size());
    if (o.frames > 1) std::printf(" x %d frames from frame %d", o.frames, o.frame_start);
    std::printf(", %d samples", o.samples);
    if (!o.shard.whole()) std::printf(", shard %d/%d", o.shard.index, o.shard.count);
    std::printf("\n");
    std::fflush(stdout);
    const BlenderCaptureStats stats = captureWithBlender(o, [&o](const CaptureProgress& p) {
        std::printf("  [%zu/%zu] %s", p.done, p.total, p.camera.c_str());
        if (o.frames > 1) std::printf(" frame %zu", p.frame);
        std::printf(": %.2f s, %s left\n", p.seconds, clock(p.eta_seconds).c_str());
        std::fflush(stdout);
    });
    std::printf("%zu rendered", stats.rendered);
    if (stats.rendered > 0) {
        std::printf(" by Blender %s in %.1f s (%.2f s each)", stats.blender_version.c_str(),
                    stats.seconds, stats.blender_seconds / double(stats.rendered));
    }
    if (stats.skipped > 0) std::printf(", %zu found finished", stats.skipped);
    if (stats.complete) {
        std::printf("; depth %.4g-%.4g m -> %s\n", stats.depth_near, stats.depth_far,
                    args.out.c_str());
    } else {
        std::printf("; cameras.json follows once every shard has finished\n");
    }
    return 0;
}

}  // namespace

Subcommand addBlender(CLI::App& app) {
    auto* sub = app.add_subcommand(
        "blender", "Render a light field and its gt views from a .blend scene with Blender");
    auto args = std::make_shared<BlenderArgs>();
    sub->add_option("SCENE", args->scene, "The Blender scene (.blend)")->required();
    sub->add_option("--out", args->out, "Output light field folder (gt views in OUT/gt)")
        ->required();
    auto* rig =
        sub->add_option("--rig", args->rig, "Rig spec, e.g. icosphere:2:0.4 (see odibr rig)");
    auto* cameras = sub->add_option("--cameras", args->cameras, "The rig as an MPEG cameras.json");
    rig->excludes(cameras);
    sub->add_option("--res", args->res, "Resolution: N or WxH (erp N: Nx(N/2))")
        ->capture_default_str();
    sub->add_option("--fov", args->fov, "Horizontal field of view in degrees (perspective)")
        ->capture_default_str();
    sub->add_option("--projection", args->projection, "perspective | erp (rig and gt views)")
        ->capture_default_str();
    sub->add_option("--center", args->centre, "Rig centre X,Y,Z in metres (Blender's world axes)")
        ->expected(3)
        ->delimiter(',')
        ->capture_default_str();
    sub->add_option("--gt", args->gt,
                    "GT views: none | centre | rings | FILE.json | RIG SPEC, joined by +")
        ->capture_default_str();
    sub->add_option("--samples", args->options.samples, "Cycles samples per pixel")
        ->capture_default_str();
    sub->add_option("--seed", args->options.seed, "Cycles' seed")->capture_default_str();
    sub->add_option("--frames", args->frames,
                    "START:COUNT Blender frames: a video light field of COUNT frames (default: the "
                    "scene's frame 1 alone)");
    sub->add_option("--color", args->color, "png (16-bit sRGB) | exr (linear float)")
        ->capture_default_str();
    sub->add_option("--background", args->background,
                    "Depth of the world background: invalid, or a distance in metres")
        ->capture_default_str();
    sub->add_option("--shard", args->shard,
                    "Render part I/N of the cameras, or auto (Slurm array)");
    sub->add_option("--blender", args->options.blender, "The Blender program")
        ->capture_default_str();
    sub->add_option("--threads", args->options.threads, "Blender's render threads (0 = all cores)")
        ->capture_default_str();
    return {sub, [args, rig, cameras]() {
                if (rig->empty() && cameras->empty()) {
                    throw Error("", "--rig", "", "give the rig: --rig SPEC or --cameras FILE");
                }
                return runBlender(*args);
            }};
}

}  // namespace odibr::cli
