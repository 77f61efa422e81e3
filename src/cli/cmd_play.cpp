// odibr play EXTENDED_LF --poses TRACE.csv --k K --out DIR: the player's step, offline.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "commands.h"
#include "odibr/atomic_file.h"
#include "odibr/error.h"
#include "odibr/evaluate.h"
#include "odibr/inpaint.h"
#include "odibr/play.h"
#include "odibr/render.h"
#include "odibr/rig.h"
#include "options.h"

namespace odibr::cli {

namespace fs = std::filesystem;

namespace {

// The command line's rendering defaults are the library's (RenderOptions).
const RenderOptions kDefaults;

struct PlayArgs {
    std::string light_field, poses, out, gt, camera, projection = "perspective", res = "512";
    std::string radius = "auto", falloff = falloffName(kDefaults.blend.window.falloff);
    std::string method = methodName(kDefaults.method), inpaint = inpaintName(kDefaults.inpaint);
    double fov = 90;
    float zband = kDefaults.blend.zband;
    int k = 3, threads = kDefaults.threads;
};

// The virtual camera's model: the first camera of a JSON file, or one from the options.
Camera viewModel(const PlayArgs& args) {
    if (!args.camera.empty()) return readCameraList(args.camera).cameras.front().camera;
    const CameraSettings settings = cameraSettingsOf(args.projection, args.res, args.fov);
    return makeCamera(settings, "view", Vec3d::Zero(), Mat3d::Identity());
}

std::string frameName(std::size_t i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame%05zu", i);
    return name;
}

// The trace's views: at its poses, else at the gt views' own, one gt view each when given.
std::vector<Camera> framesOf(const PlayArgs& args, const LightField& gt) {
    std::vector<Camera> views;
    if (!args.poses.empty()) {
        const Camera model = viewModel(args);
        const std::vector<Pose> poses = readPoseTrace(args.poses);
        for (std::size_t i = 0; i < poses.size(); ++i)
            views.push_back(cameraAtPose(model, poses[i], frameName(i)));
        if (!args.gt.empty() && gt.views.size() != views.size()) {
            throw Error(args.gt, "cameras", std::to_string(gt.views.size()),
                        "expected one gt view per pose (" + std::to_string(views.size()) + ")");
        }
    } else {
        for (std::size_t i = 0; i < gt.views.size(); ++i) {
            views.push_back(gt.views[i].camera());
            views.back().name = frameName(i);
        }
    }
    return views;
}

int runPlay(const PlayArgs& args) {
    const auto threads = limitThreads(args.threads);
    if (args.method != "ray" && args.method != "warp") {
        throw Error("", "--method", args.method, "expected ray or warp");
    }
    if (!(args.zband >= 0) || !std::isfinite(args.zband)) {
        throw Error("", "--zband", std::to_string(args.zband), "expected a finite number >= 0");
    }
    if (args.poses.empty() && args.gt.empty()) {
        throw Error("", "--poses", "", "give a pose trace, or --gt to play the gt views' poses");
    }
    if (fs::exists(args.out) && !fs::is_directory(args.out)) {
        throw Error("", "--out", args.out, "exists and is not a folder");
    }
    PlaySettings settings;
    settings.k = args.k;
    settings.blend.window.falloff = parseFalloff(args.falloff);
    settings.blend.window.radius = parseRadius(args.radius);
    settings.blend.zband = args.zband;
    settings.forward_warp = args.method == "warp";
    const Inpaint inpaint = parseInpaint(args.inpaint);

    // Every view of the trace, and its gt view when there is one.
    LightField gt;
    if (!args.gt.empty()) gt = loadLightField(args.gt);
    const std::vector<Camera> views = framesOf(args, gt);
    Player player(args.light_field, settings);
    if (std::size_t(args.k) > player.extensionCameras()) {
        std::fprintf(stderr,
                     "odibr: warning: --k %d, but the extension has %zu cameras: every frame "
                     "uses all of them\n",
                     args.k, player.extensionCameras());
    }

    fs::create_directories(args.out);
    std::ostringstream csv;
    csv.precision(9);
    csv << "frame,x,y,z,cameras,reused,load_s,render_s,holes" << (gt.views.empty() ? "" : ",psnr")
        << "\n";
    double total = 0, render_total = 0, psnr_total = 0;
    std::size_t reused = 0, psnr_frames = 0;
    for (std::size_t i = 0; i < views.size(); ++i) {
        FrameStats stats;
        Film film = player.render(views[i], &stats);
        // As `render` does: the holes filled, their mask (and the figures below) as rendered.
        if (inpaint == Inpaint::Depth) (void)fillHoles(film);
        writeFilm(args.out, views[i].name, film);
        total += stats.load_seconds + stats.render_seconds;
        render_total += stats.render_seconds;
        reused += stats.reused;
        std::string names;
        for (const std::string& n : stats.cameras) names += (names.empty() ? "" : " ") + n;
        csv << views[i].name << ',' << views[i].C.x() << ',' << views[i].C.y() << ','
            << views[i].C.z() << ',' << names << ',' << stats.reused << ',' << stats.load_seconds
            << ',' << stats.render_seconds << ',' << film.holeFraction();
        if (!gt.views.empty()) {
            const double psnr = evaluateFilm(film, gt.views[i]).psnr_valid;
            csv << ',' << psnr;
            if (std::isfinite(psnr)) {
                psnr_total += psnr;
                ++psnr_frames;
            }
        }
        csv << '\n';
    }
    writeTextAtomically(fs::path(args.out) / "frames.csv", csv.str());
    const double n = double(views.size());
    std::printf(
        "%zu frames, k = %d of %zu extension positions, method %s, radius %.4f m: "
        "%.4f s per frame (rendering %.4f s; %zu frames reused the cameras before)\n",
        views.size(), args.k, player.extensionCameras(), args.method.c_str(), player.radius(),
        total / n, render_total / n, reused);
    if (psnr_frames > 0) {
        std::printf("PSNR against %s (holes excluded): %.2f dB on average\n", args.gt.c_str(),
                    psnr_total / double(psnr_frames));
    }
    std::printf("-> %s/frames.csv\n", args.out.c_str());
    return 0;
}

}  // namespace

Subcommand addPlay(CLI::App& app) {
    auto* sub = app.add_subcommand(
        "play", "Render a pose trace from the k nearest cameras of an extended light field");
    auto args = std::make_shared<PlayArgs>();
    sub->add_option("EXTENDED_LF", args->light_field, "Extended light field (odibr extend)")
        ->required();
    sub->add_option("--poses", args->poses, "Pose trace CSV: X,Y,Z,Yaw,Pitch,Roll per line");
    sub->add_option("--out", args->out, "Output folder for the frames")->required();
    sub->add_option("--k", args->k, "Extension cameras per frame")->capture_default_str();
    sub->add_option("--gt", args->gt,
                    "GT light field: one view per pose, compared with the frames (its poses when "
                    "--poses is not given)");
    sub->add_option("--camera", args->camera, "The view's intrinsics: the first camera of a JSON");
    sub->add_option("--projection", args->projection, "The view: perspective | erp")
        ->capture_default_str();
    sub->add_option("--res", args->res, "The view: N or WxH")->capture_default_str();
    sub->add_option("--fov", args->fov, "The view: horizontal field of view in degrees")
        ->capture_default_str();
    sub->add_option("--method", args->method, "Renderer: ray | warp")->capture_default_str();
    sub->add_option("--falloff", args->falloff, "Disk fall-off: gaussian | linear")
        ->capture_default_str();
    sub->add_option("--radius", args->radius,
                    "Disk radius: auto (base factor x the extension's spacing) | metres")
        ->capture_default_str();
    sub->add_option("--zband", args->zband, "Relative depth band that blends with the nearest")
        ->capture_default_str();
    sub->add_option("--inpaint", args->inpaint,
                    "Fill holes: depth (push-pull from the background side; the mask keeps them) "
                    "| none")
        ->capture_default_str();
    sub->add_option("--threads", args->threads, "Worker threads (0 = all cores)")
        ->capture_default_str();
    return {sub, [args]() { return runPlay(*args); }};
}

}  // namespace odibr::cli
