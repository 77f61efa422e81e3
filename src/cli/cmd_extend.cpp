// odibr extend LIGHTFIELD --volume SPEC --max-dist D --out DIR: renders extension cameras
// through a volume into a light field; resumable, shardable, and shared across MPI ranks.

#include <cmath>
#include <cstdio>
#include <memory>

#include "commands.h"
#include "odibr/error.h"
#include "odibr/extend.h"
#include "odibr/interrupt.h"
#include "options.h"

namespace odibr::cli {

namespace {

// The command line's rendering defaults are the library's (RenderOptions).
const RenderOptions kDefaults;

struct ExtendArgs {
    std::string light_field, out, volume, lattice = "bcc", projection = "erp", res = "2048x1024";
    std::string shard, radius = "auto", falloff = falloffName(kDefaults.blend.window.falloff);
    double max_dist = 0, fov = 90;
    float zband = kDefaults.blend.zband;
    int k = 1, edge_samples = kDefaults.edge_samples_per_axis;
    int edge_subdivision = kDefaults.edge_subdivision, threads = kDefaults.threads;
    bool exact = kDefaults.exact;
    std::string depth_repair = depthRepairName(kDefaults.depth_repair.mode);
    std::vector<double> centre, depth_range;
    bool merge = false, quiet = false;
};

int runMerge(const ExtendArgs& args) {
    const std::size_t views = mergeExtension(args.out);
    std::printf("%zu views -> %s/cameras.json\n", views, args.out.c_str());
    return 0;
}

ExtendOptions optionsOf(const ExtendArgs& args) {
    if (args.light_field.empty())
        throw Error("", "LIGHTFIELD", "", "missing (only --merge goes without)");
    if (args.volume.empty()) throw Error("", "--volume", "", "missing");
    if (!(args.zband >= 0) || !std::isfinite(args.zband)) {
        throw Error("", "--zband", std::to_string(args.zband), "expected a finite number >= 0");
    }
    ExtendOptions o;
    o.light_field = args.light_field;
    o.out = args.out;
    o.centre_given = !args.centre.empty();
    o.volume = parseVolume(args.volume, o.centre_given
                                            ? Vec3d(args.centre[0], args.centre[1], args.centre[2])
                                            : Vec3d::Zero());
    o.covering.lattice = parseLattice(args.lattice);
    o.covering.max_dist = args.max_dist;
    o.covering.k = args.k;
    o.cameras.projection = parseExtensionProjection(args.projection);
    parseExtensionResolution(args.res, o.cameras);
    o.cameras.fov_deg = args.fov;
    o.depth_range_given = !args.depth_range.empty();
    if (o.depth_range_given) {
        o.cameras.depth_near = args.depth_range[0];
        o.cameras.depth_far = args.depth_range[1];
    }
    o.render.blend.window.falloff = parseFalloff(args.falloff);
    o.render.blend.window.radius = parseRadius(args.radius);
    o.render.blend.zband = args.zband;
    o.render.edge_samples_per_axis = args.edge_samples;
    o.render.edge_subdivision = args.edge_subdivision;
    o.render.exact = args.exact;
    o.render.depth_repair.mode = parseDepthRepair(args.depth_repair);
    o.shard = parseShard(args.shard);
    o.quiet = args.quiet;
    return o;
}

int runExtend(const ExtendArgs& args) {
    if (args.merge) return runMerge(args);
    installInterruptHandlers();
    const auto threads = limitThreads(args.threads);
    ExtendOptions options = optionsOf(args);
    options.on_plan = [](const ExtendPlan& p) {
        std::printf(
            "%s around (%.3f, %.3f, %.3f): %zu extension cameras (%zu images), spacing "
            "%.4g m, estimated storage %s\n",
            p.arrangement.c_str(), p.centre.x(), p.centre.y(), p.centre.z(), p.points, p.cameras,
            p.spacing, storageText(p.storage_bytes).c_str());
        std::printf("disk radius %.4f m%s; this share: images %zu to %zu, %zu already done\n",
                    p.radius.radius, p.radius_auto ? " (auto)" : "", p.range.first,
                    p.range.last == 0 ? 0 : p.range.last - 1, p.skipped);
        std::fflush(stdout);
    };
    const ExtendSummary s = runExtension(options);
    if (!s.report) return 0;
    const double minutes = s.seconds / 60;
    std::printf(
        "%zu views in the job, %zu in this share: %zu already done, %zu rendered in %.1f s"
        " (%.1f views/min)\n",
        s.cameras, s.assigned, s.skipped, s.rendered, s.seconds,
        minutes > 0 ? double(s.rendered) / minutes : 0.0);
    if (!s.per_rank.empty()) {
        std::printf("views per MPI rank:");
        for (const std::size_t n : s.per_rank) std::printf(" %zu", n);
        std::printf("\n");
    }
    std::printf(s.complete ? "complete -> %s/cameras.json\n"
                           : "this share is done; %s/cameras.json follows when every share is\n",
                args.out.c_str());
    return 0;
}

}  // namespace

Subcommand addExtend(CLI::App& app) {
    auto* sub = app.add_subcommand(
        "extend", "Render extension cameras through a volume into a new light field");
    auto args = std::make_shared<ExtendArgs>();
    sub->add_option("LIGHTFIELD", args->light_field, "Input light field folder");
    sub->add_option("--out", args->out, "Output folder (the extended light field)")->required();
    sub->add_flag("--merge", args->merge,
                  "Only write OUT/cameras.json once every view of the job there is done");
    sub->add_option("--volume", args->volume, "box:W,H,D (along X,Y,Z) | sphere:R | cylinder:R,H");
    sub->add_option("--center", args->centre, "Volume centre X,Y,Z (default: the input rig centre)")
        ->expected(3)
        ->delimiter(',');
    sub->add_option("--max-dist", args->max_dist,
                    "Largest distance to the k-th nearest camera (m)");
    sub->add_option("--k", args->k, "Extension cameras within max_dist of every point")
        ->capture_default_str();
    sub->add_option("--lattice", args->lattice, "bcc | fcc | hcp | hex2d")->capture_default_str();
    sub->add_option("--projection", args->projection, "erp | cubemap | perspective")
        ->capture_default_str();
    sub->add_option("--res", args->res, "WxH or N (erp: N x N/2; cubemap: face N x N)")
        ->capture_default_str();
    sub->add_option("--fov", args->fov, "Horizontal field of view in degrees (perspective)")
        ->capture_default_str();
    sub->add_option("--depth-range", args->depth_range,
                    "Declared depth range NEAR,FAR (default: the inputs' widest)")
        ->expected(2)
        ->delimiter(',');
    sub->add_option("--shard", args->shard, "Render only chunk I/N of the views, or auto (Slurm)");
    sub->add_option("--falloff", args->falloff, "Disk fall-off: gaussian | linear")
        ->capture_default_str();
    sub->add_option("--radius", args->radius, "Disk radius: auto | metres")->capture_default_str();
    sub->add_option("--zband", args->zband, "Relative depth band that blends with the nearest")
        ->capture_default_str();
    sub->add_option("--edge-samples", args->edge_samples,
                    "At least n x n colour rays for pixels on a depth edge")
        ->capture_default_str()
        ->check(CLI::Range(1, 8));
    sub->add_option("--edge-subdivision", args->edge_subdivision,
                    "The depth-edge band as s x s sub-pixels (1 = pixel scale)")
        ->capture_default_str()
        ->check(CLI::Range(1, 4));
    sub->add_flag("--exact", args->exact,
                  "Trace every active camera of a ray (the reference for the default fast path)");
    sub->add_option("--depth-repair", args->depth_repair,
                    "Soft (estimated) depth edges of the inputs repaired first: auto | on | off")
        ->capture_default_str();
    sub->add_option("--threads", args->threads, "Worker threads (0 = all cores)")
        ->capture_default_str();
    sub->add_flag("--quiet", args->quiet, "No progress line");
    return {sub, [args]() { return runExtend(*args); }};
}

}  // namespace odibr::cli
