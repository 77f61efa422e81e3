// odibr render LIGHTFIELD --views VIEWS.json --out DIR: renders virtual views.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>

#include "commands.h"
#include "odibr/atomic_file.h"
#include "odibr/cube_faces.h"
#include "odibr/disk_pattern.h"
#include "odibr/error.h"
#include "odibr/forward_warper.h"
#include "odibr/image_io.h"
#include "odibr/inpaint.h"
#include "odibr/interrupt.h"
#include "odibr/lightfield.h"
#include "odibr/preprocess.h"
#include "odibr/ray_renderer.h"
#include "options.h"

namespace odibr::cli {

namespace fs = std::filesystem;

namespace {

struct RenderArgs {
    std::string light_field, views, out;
    std::string method = "ray", falloff = "gaussian", radius = "auto", rounding = "hybrid";
    float zband = kDefaultZBand;
    std::string inputs, only;
    int threads = 0;
    std::string max_memory;
    int edge_samples = 3;
    std::string inpaint = "none", debug;
    bool fix_edges = false;
    bool cubemap = false;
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

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::vector<CameraEntry> selectViews(const std::string& file, CameraList list,
                                     const std::vector<std::string>& only) {
    if (only.empty()) return list.cameras;
    std::vector<CameraEntry> kept;
    std::set<std::string> wanted(only.begin(), only.end());
    for (auto& entry : list.cameras) {
        if (wanted.erase(entry.camera.name)) kept.push_back(std::move(entry));
    }
    if (!wanted.empty()) throw Error(file, "--only", *wanted.begin(), "no view of that name");
    return kept;
}

// Each view as the six faces of its cubemap, at the view's angular resolution.
std::vector<CameraEntry> cubemapFacesOf(const std::vector<CameraEntry>& views) {
    std::vector<CameraEntry> faces;
    for (const CameraEntry& view : views) {
        for (const Camera& face : cubeFaceCameras(view.camera, cubeFaceSize(view.camera))) {
            CameraEntry entry = view;
            entry.camera = face;
            entry.depth_is_distance = false;
            faces.push_back(entry);
        }
    }
    return faces;
}

int runRender(const RenderArgs& args) {
    installInterruptHandlers();
    const auto threads = limitThreads(args.threads);
    if (args.method != "warp" && args.method != "ray") {
        throw Error("", "--method", args.method, "expected ray or warp");
    }
    const std::size_t max_memory = parseMemorySize(args.max_memory);
    if (!(args.zband >= 0) || !std::isfinite(args.zband)) {
        throw Error("", "--zband", std::to_string(args.zband), "expected a finite number >= 0");
    }
    BlendSettings blend;
    blend.window.falloff = parseFalloff(args.falloff);
    blend.zband = args.zband;
    const Rounding rounding = parseRounding(args.rounding);
    const double fixed_radius = parseRadius(args.radius);
    const Inpaint inpaint = parseInpaint(args.inpaint);
    const bool disk_pattern = parseDebug(args.debug);

    // Everything that can fail on bad input happens before OUT is touched.
    if (fs::exists(args.out) && !fs::is_directory(args.out)) {
        throw Error("", "--out", args.out, "exists and is not a folder");
    }
    const auto start = std::chrono::steady_clock::now();
    std::vector<CameraEntry> views =
        selectViews(args.views, readCameraList(args.views), splitList(args.only));
    if (args.cubemap) views = cubemapFacesOf(views);
    LightField lf = loadLightField(args.light_field, splitList(args.inputs));
    EdgeFixStats edges;
    if (args.fix_edges) edges = fixDepthEdges(lf);
    std::vector<Camera> view_cameras;
    for (const auto& v : views) view_cameras.push_back(v.camera);
    RadiusChoice radius;
    if (fixed_radius > 0) {
        radius.radius = fixed_radius;
    } else {
        radius = chooseAutoRadius(lf.cameras(), view_cameras, blend.window.falloff);
    }
    blend.window.radius = radius.radius;
    std::unique_ptr<Renderer> renderer;
    const RayRenderer* ray = nullptr;
    if (args.method == "warp") {
        renderer = std::make_unique<ForwardWarper>(lf, blend, rounding);
    } else {
        RaySettings settings;
        settings.blend = blend;
        settings.max_memory_bytes = max_memory;
        settings.edge_samples_per_axis = args.edge_samples;
        auto r = std::make_unique<RayRenderer>(lf, settings);
        r->prepare(view_cameras);
        ray = r.get();
        renderer = std::move(r);
    }
    const double setup_seconds = secondsSince(start);
    std::printf("%zu inputs, %zu views, method %s, %s fall-off, radius %.4f m%s, setup %.3f s\n",
                lf.views.size(), views.size(), args.method.c_str(),
                falloffName(blend.window.falloff), radius.radius, fixed_radius > 0 ? "" : " (auto)",
                setup_seconds);
    if (args.fix_edges) {
        std::printf("fixed edges: %zu of %zu edge pixels recoloured\n", edges.fixed(),
                    edges.edge_pixels);
    }

    const fs::path out(args.out);
    fs::create_directories(out);
    nlohmann::json report_views = nlohmann::json::array();
    CameraList written;
    written.content_name = "odibr render of " + lf.content_name;
    for (CameraEntry entry : views) {
        const auto view_start = std::chrono::steady_clock::now();
        Film film = renderer->render(entry.camera);
        const double seconds = secondsSince(view_start);
        // Filling leaves the hole mask as rendered, so holes and psnr_valid stay the renderer's.
        const std::size_t filled = inpaint == Inpaint::Depth ? fillHoles(film) : 0;
        writeFilm(out, entry.camera.name, film);
        if (disk_pattern) {
            writeImageFile(out / (entry.camera.name + "_disks.png"),
                           diskPattern(entry.camera, lf.cameras(), blend.window),
                           SampleType::Uint8);
        }
        std::printf("  %-28s %7.3f s  holes %6.3f %%\n", entry.camera.name.c_str(), seconds,
                    100.0 * film.holeFraction());
        std::fflush(stdout);
        report_views.push_back({{"name", entry.camera.name},
                                {"seconds", seconds},
                                {"hole_fraction", film.holeFraction()}});
        if (inpaint != Inpaint::None) report_views.back()["filled_pixels"] = filled;
        const FilmFiles files = filmFilesOf(entry.camera.name);
        entry.color_file = files.color;
        entry.depth_file = files.depth;
        entry.bit_depth_color = 8;
        written.cameras.push_back(entry);
    }
    writeCameraList(out / "cameras.json", written);
    nlohmann::json report = {{"method", args.method},
                             {"setup_seconds", setup_seconds},
                             {"falloff", falloffName(blend.window.falloff)},
                             {"radius", radius.radius},
                             {"radius_auto", fixed_radius == 0},
                             {"zband", blend.zband},
                             {"rounding", roundingName(rounding)},
                             {"inputs", lf.views.size()},
                             {"inpaint", inpaintName(inpaint)},
                             {"fix_edges", args.fix_edges},
                             {"debug", splitList(args.debug)},
                             {"views", report_views}};
    if (args.fix_edges) {
        report["edge_fix"] = {{"edge_pixels", edges.edge_pixels},
                              {"foreground_fixed", edges.foreground_fixed},
                              {"background_fixed", edges.background_fixed}};
    }
    if (ray) {
        const RayStats stats = ray->stats();
        report["ray"] = {{"scene_builds", stats.scene_builds},
                         {"surfels", stats.surfels},
                         {"scene_bytes_peak", stats.scene_bytes_peak},
                         {"build_seconds", stats.build_seconds},
                         {"active_cameras_per_ray",
                          stats.rays ? double(stats.camera_rays) / double(stats.rays) : 0.0}};
    }
    writeTextAtomically(out / "report.json", report.dump(1) + "\n");
    return 0;
}

}  // namespace

Subcommand addRender(CLI::App& app) {
    auto* sub = app.add_subcommand("render", "Render virtual views of a light field");
    auto args = std::make_shared<RenderArgs>();
    sub->add_option("LIGHTFIELD", args->light_field, "Input light field folder")->required();
    sub->add_option("--views", args->views, "MPEG cameras.json of the virtual views")->required();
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
    sub->add_flag("--cubemap", args->cubemap,
                  "Render each view as six 90° faces <Name>_px, _nx, _py, _ny, _pz, _nz");
    sub->add_option("--edge-samples", args->edge_samples,
                    "Ray renderer: n × n colour rays for pixels on a depth edge (1 = off)")
        ->capture_default_str()
        ->check(CLI::Range(1, 8));
    sub->add_option("--max-memory", args->max_memory,
                    "Budget for surfel scenes, e.g. 8G (default: half the machine's memory)");
    sub->add_option("--inpaint", args->inpaint,
                    "Fill holes: none | depth (push-pull from the background side)")
        ->capture_default_str();
    sub->add_flag("--fix-edges", args->fix_edges,
                  "Recolour input pixels whose colour belongs across a depth edge");
    sub->add_option("--debug", args->debug,
                    "Diagnostic images per view: disk-pattern (<Name>_disks.png)");
    sub->add_option("--threads", args->threads, "Worker threads (0 = all cores)")
        ->capture_default_str();
    return {sub, [args]() { return runRender(*args); }};
}

}  // namespace odibr::cli
