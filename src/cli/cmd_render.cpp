// odibr render LIGHTFIELD --views VIEWS.json --out DIR: renders virtual views. Options in,
// the library's pipeline (render.h) out.

#include <chrono>
#include <cstdio>
#include <memory>

#include "commands.h"
#include "odibr/error.h"
#include "odibr/interrupt.h"
#include "odibr/render.h"
#include "odibr/render_job.h"
#include "options.h"

namespace odibr::cli {

namespace fs = std::filesystem;

namespace {

// The command line's defaults are the library's (RenderOptions).
const RenderOptions kDefaults;

struct RenderArgs {
    std::string light_field, views, out;
    std::string method = methodName(kDefaults.method);
    std::string falloff = falloffName(kDefaults.blend.window.falloff), radius = "auto";
    std::string rounding = roundingName(kDefaults.rounding);
    float zband = kDefaults.blend.zband;
    std::string inputs, only;
    int threads = kDefaults.threads;
    std::string max_memory;
    int edge_samples = kDefaults.edge_samples_per_axis;
    int edge_subdivision = kDefaults.edge_subdivision;
    std::string inpaint = inpaintName(kDefaults.inpaint), debug, frames, out_format = "png", poses;
    bool fix_edges = kDefaults.fix_edges;
    std::string depth_repair = depthRepairName(kDefaults.depth_repair.mode);
    bool cubemap = false;
    bool exact = kDefaults.exact;
    std::string view_dependent = viewDependentName(kDefaults.view_dependent), layers;
    std::string shard, tiles;
    bool merge = false;
};

// --debug NAME,...: the diagnostic images to write beside each view; true for disk-pattern.
bool parseDebug(const std::string& text) {
    bool disk_pattern = false;
    for (const std::string& name : splitList(text)) {
        if (name != "disk-pattern") throw Error("", "--debug", name, "expected disk-pattern");
        disk_pattern = true;
    }
    return disk_pattern;
}

std::vector<CameraEntry> selectViews(const std::string& file, CameraList list,
                                     const std::vector<std::string>& only) {
    std::string unknown;
    std::vector<CameraEntry> kept = camerasNamed(std::move(list.cameras), only, unknown);
    if (!unknown.empty()) throw Error(file, "--only", unknown, "no view of that name");
    return kept;
}

int runMerge(const RenderArgs& args) {
    const std::size_t views = mergeRenderJob(args.out);
    std::printf("%zu views -> %s/cameras.json\n", views, args.out.c_str());
    return 0;
}

// The render in parts: sharded, tiled or across MPI ranks.
int runParts(const RenderArgs& args, FolderRender request, const RenderOptions& options) {
    RenderJob job;
    job.folder = std::move(request);
    job.tiles = parseTiling(args.tiles);
    job.shard = parseShard(args.shard);
    const RenderJobSummary s = runRenderJob(job, options);
    if (!s.report) return 0;
    std::printf(
        "%zu parts in the job, %zu in this share: %zu already done, %zu rendered in %.1f s\n",
        s.parts, s.assigned, s.skipped, s.rendered, s.seconds);
    if (!s.per_rank.empty()) {
        std::printf("parts per MPI rank:");
        for (const std::size_t n : s.per_rank) std::printf(" %zu", n);
        std::printf("\n");
    }
    std::printf(s.merged
                    ? "complete -> %s/cameras.json\n"
                    : "this share is done; when every share is: odibr render --merge --out %s\n",
                args.out.c_str());
    return 0;
}

int runRender(const RenderArgs& args) {
    if (args.merge) return runMerge(args);
    if (args.light_field.empty()) {
        throw Error("", "LIGHTFIELD", "", "missing (only --merge goes without)");
    }
    if (args.views.empty()) throw Error("", "--views", "", "missing (only --merge goes without)");
    installInterruptHandlers();
    RenderOptions options;
    options.method = parseMethod(args.method);
    options.max_memory_bytes = parseMemorySize(args.max_memory);
    options.blend.window.falloff = parseFalloff(args.falloff);
    options.blend.window.radius = parseRadius(args.radius);
    options.blend.zband = args.zband;
    options.rounding = parseRounding(args.rounding);
    options.inpaint = parseInpaint(args.inpaint);
    options.edge_samples_per_axis = args.edge_samples;
    options.edge_subdivision = args.edge_subdivision;
    options.exact = args.exact;
    options.fix_edges = args.fix_edges;
    options.depth_repair.mode = parseDepthRepair(args.depth_repair);
    options.threads = args.threads;
    options.view_dependent = parseViewDependent(args.view_dependent);
    options.layers = args.layers;
    validate(options);

    FolderRender request;
    request.light_field = args.light_field;
    request.inputs = splitList(args.inputs);
    request.out = args.out;
    request.disk_pattern = parseDebug(args.debug);
    // A folder stands for its cameras.json, as it does for the light field.
    const fs::path views_file = cameraFileOf(args.views);
    request.views =
        selectViews(views_file.string(), readCameraList(views_file), splitList(args.only));
    if (args.cubemap) request.views = cubemapFacesOf(request.views);
    request.yuv_output = args.out_format == "yuv";
    if (!args.poses.empty()) {
        if (args.frames.empty()) {
            throw Error(args.poses, "--poses", args.poses, "needs --frames (a pose per frame)");
        }
        request.poses = readPoseTrace(args.poses);
    }
    if (!args.frames.empty()) {
        request.frames = parseFrameRange(args.frames, framesOfLightField(args.light_field));
    }
    const auto started = std::chrono::steady_clock::now();
    request.on_frame = [&](std::size_t frame, double seconds) {
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        const double per_minute = 60.0 * double(frame + 1) / elapsed;
        const double eta = elapsed / double(frame + 1) * double(request.frames.count - frame - 1);
        std::printf("frame %zu/%zu (input frame %zu): %.3f s, %.1f frames/min, ETA %.0f s\n",
                    frame + 1, request.frames.count, request.frames.start + frame, seconds,
                    per_minute, eta);
        std::fflush(stdout);
    };
    request.on_setup = [&](const RenderReport& r) {
        std::printf(
            "%zu inputs, %zu views, method %s, %s fall-off, radius %.4f m%s, setup %.3f s\n",
            r.inputs, request.views.size(), methodName(r.method),
            falloffName(r.options.blend.window.falloff), r.radius.radius,
            r.radius_auto ? " (auto)" : "", r.setup_seconds);
        std::size_t repaired = 0, changed = 0;
        for (const DepthRepairStats& s : r.conditioning.depth_repair) {
            repaired += s.repaired;
            changed += s.changed;
        }
        if (repaired > 0) {
            std::printf(
                "depth repaired in %zu of %zu inputs: %zu ramp pixels given a side's depth\n",
                repaired, r.conditioning.depth_repair.size(), changed);
        }
        if (r.conditioning.edge_fix) {
            std::printf("fixed edges: %zu of %zu edge pixels recoloured\n",
                        r.conditioning.edge_fix->fixed(), r.conditioning.edge_fix->edge_pixels);
        }
    };
    request.on_view = [](const ViewReport& v) {
        std::printf("  %-28s %7.3f s  holes %6.3f %%\n", v.name.c_str(), v.seconds,
                    100.0 * v.hole_fraction);
        std::fflush(stdout);
    };
    if (!args.shard.empty() || !args.tiles.empty() || launchedRanks() > 1) {
        return runParts(args, std::move(request), options);
    }
    (void)renderToFolder(request, options);
    return 0;
}

}  // namespace

Subcommand addRender(CLI::App& app) {
    auto* sub = app.add_subcommand("render", "Render virtual views of a light field");
    auto args = std::make_shared<RenderArgs>();
    sub->add_option("LIGHTFIELD", args->light_field, "Input light field folder");
    sub->add_option("--views", args->views, "MPEG cameras.json of the virtual views");
    sub->add_option("--out", args->out, "Output folder (written as a light field)")->required();
    sub->add_option("--method", args->method, "Renderer: ray (surfels) | warp (forward warping)")
        ->capture_default_str();
    sub->add_option("--falloff", args->falloff, "Disk fall-off: gaussian | linear")
        ->capture_default_str();
    sub->add_option("--radius", args->radius, "Disk radius: auto | metres")->capture_default_str();
    sub->add_option("--rounding", args->rounding, "Warp rounding: hybrid | nearest | four")
        ->capture_default_str();
    sub->add_option("--zband", args->zband, "Relative depth band that blends with the nearest")
        ->capture_default_str();
    sub->add_option("--inputs", args->inputs, "Use only these input cameras (NAME,...)");
    sub->add_option("--only", args->only, "Render only these views (NAME,...)");
    sub->add_option("--frames", args->frames,
                    "START:COUNT: render these frames of a video light field, each view as "
                    "<Name>_f0000.png ... (default: the still light field, frame 0)");
    sub->add_option("--poses", args->poses,
                    "MPEG pose trace (X,Y,Z,Yaw,Pitch,Roll per line): frame k of every view is "
                    "moved by line k, added to the view's own pose as RVS does");
    sub->add_option("--out-format", args->out_format,
                    "png (8-bit sRGB colour, float EXR depth per view and frame) or yuv (raw "
                    "4:2:0 colour and depth files per view, frames appended, as the inputs)")
        ->capture_default_str()
        ->check(CLI::IsMember({"png", "yuv"}));
    sub->add_flag("--cubemap", args->cubemap,
                  "Render each view as six 90° faces <Name>_px, _nx, _py, _ny, _pz, _nz");
    sub->add_option("--edge-samples", args->edge_samples,
                    "Ray renderer: at least n × n colour rays for pixels on a depth edge")
        ->capture_default_str()
        ->check(CLI::Range(1, 8));
    sub->add_option("--edge-subdivision", args->edge_subdivision,
                    "Ray renderer: the depth-edge band as s × s sub-pixels (1 = pixel scale)")
        ->capture_default_str()
        ->check(CLI::Range(1, 4));
    sub->add_flag("--exact", args->exact,
                  "Ray renderer: trace every active camera of a ray instead of taking the "
                  "others' hits from their depth maps where the strongest agree (the reference)");
    sub->add_option("--max-memory", args->max_memory,
                    "Budget for surfel scenes, e.g. 8G (default: half the machine's memory)");
    sub->add_option(
           "--inpaint", args->inpaint,
           "Fill holes: depth (push-pull from the background side; the mask keeps them) | none")
        ->capture_default_str();
    sub->add_flag("--fix-edges", args->fix_edges,
                  "Recolour input pixels whose colour belongs across a depth edge");
    sub->add_option("--depth-repair", args->depth_repair,
                    "Soft (estimated) depth edges of the inputs repaired first: auto (inputs "
                    "found to have them) | on | off")
        ->capture_default_str();
    sub->add_option("--debug", args->debug,
                    "Diagnostic images per view: disk-pattern (<Name>_disks.png)");
    sub->add_option("--threads", args->threads, "Worker threads (0 = all cores)")
        ->capture_default_str();
    sub->add_option("--view-dependent", args->view_dependent,
                    "Parallax layer for mirrors, glass, water: auto (screened inputs) | on | off")
        ->capture_default_str();
    sub->add_option("--shard", args->shard,
                    "Render only part I/N of the job (views x frames x tiles), or auto (Slurm "
                    "job array); merge with --merge when every shard is done");
    sub->add_option("--tiles", args->tiles,
                    "RxC: cut each view into tiles, each a part of the job of its own");
    sub->add_flag("--merge", args->merge,
                  "Assemble the parts of a job in --out into its views (after every shard)");
    sub->add_option("--layers", args->layers,
                    "Use the view-dependent analysis in this folder (odibr analyze --out)");
    return {sub, [args]() { return runRender(*args); }};
}

}  // namespace odibr::cli
