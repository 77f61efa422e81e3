#include "odibr/render.h"

#include <sys/resource.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>

#include "odibr/atomic_file.h"
#include "odibr/cube_faces.h"
#include "odibr/disk_pattern.h"
#include "odibr/error.h"
#include "odibr/image_io.h"
#include "odibr/interrupt.h"
#include "ray/ray_renderer.h"
#include "render/frame_renderer.h"
#include "render/layered_renderer.h"
#include "render/view_output.h"
#include "warp/forward_warper.h"

namespace odibr {

namespace fs = std::filesystem;

namespace {

// User and system time of every thread of the process.
double processCpuSeconds() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const auto seconds = [](const timeval& t) {
        return double(t.tv_sec) + 1e-6 * double(t.tv_usec);
    };
    return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

nlohmann::json reportObject(const RenderReport& report);

double flaggedFraction(const Film& film) {
    if (film.flag.empty()) return 0;
    const auto flagged = std::count_if(film.flag.pixels.begin(), film.flag.pixels.end(),
                                       [](float f) { return f >= 0.5f; });
    return double(flagged) / double(film.flag.pixelCount());
}

void require(bool ok, const std::string& field, const std::string& value,
             const std::string& reason) {
    if (!ok) throw Error("", field, value, reason);
}

}  // namespace

const char* methodName(Method method) {
    return method == Method::Warp ? "warp" : "ray";
}

std::optional<Method> methodFromName(const std::string& name) {
    if (name == "ray") return Method::Ray;
    if (name == "warp") return Method::Warp;
    return std::nullopt;
}

const char* roundingName(Rounding rounding) {
    switch (rounding) {
        case Rounding::Nearest:
            return "nearest";
        case Rounding::Four:
            return "four";
        case Rounding::Hybrid:
            return "hybrid";
    }
    return "?";
}

const char* viewDependentName(ViewDependent mode) {
    switch (mode) {
        case ViewDependent::Auto:
            return "auto";
        case ViewDependent::On:
            return "on";
        case ViewDependent::Off:
            return "off";
    }
    return "?";
}

std::optional<ViewDependent> viewDependentFromName(const std::string& name) {
    if (name == "auto") return ViewDependent::Auto;
    if (name == "on") return ViewDependent::On;
    if (name == "off") return ViewDependent::Off;
    return std::nullopt;
}

std::optional<Rounding> roundingFromName(const std::string& name) {
    if (name == "nearest") return Rounding::Nearest;
    if (name == "four") return Rounding::Four;
    if (name == "hybrid") return Rounding::Hybrid;
    return std::nullopt;
}

void validate(const RenderOptions& o) {
    require(o.blend.zband >= 0 && std::isfinite(o.blend.zband), "zband",
            std::to_string(o.blend.zband), "expected a finite number >= 0");
    require(o.blend.window.radius >= 0 && std::isfinite(o.blend.window.radius), "window.radius",
            std::to_string(o.blend.window.radius), "expected a length >= 0 (0 = auto)");
    require(o.edge_samples_per_axis >= 1 && o.edge_samples_per_axis <= 8, "edge_samples_per_axis",
            std::to_string(o.edge_samples_per_axis), "expected 1 to 8");
    require(o.edge_subdivision >= 1 && o.edge_subdivision <= 4, "edge_subdivision",
            std::to_string(o.edge_subdivision), "expected 1 to 4");
    require(o.tile_size >= 1, "tile_size", std::to_string(o.tile_size), "expected >= 1");
    require(o.threads >= 0, "threads", std::to_string(o.threads), "expected 0 (all cores) or more");
    require(o.surfels.edge_threshold > 0 && std::isfinite(o.surfels.edge_threshold),
            "surfels.edge_threshold", std::to_string(o.surfels.edge_threshold),
            "expected a finite number > 0");
    require(o.surfels.max_stretch >= 1 && std::isfinite(o.surfels.max_stretch),
            "surfels.max_stretch", std::to_string(o.surfels.max_stretch),
            "expected a finite number >= 1");
}

RadiusChoice radiusFor(const LightField& light_field, const std::vector<Camera>& views,
                       const BlendSettings& blend) {
    if (blend.window.radius > 0) {
        RadiusChoice fixed;
        fixed.radius = blend.window.radius;
        return fixed;
    }
    require(!views.empty(), "window.radius", "auto", "no views to choose the radius for");
    return chooseAutoRadius(light_field.cameras(), views, blend.window.falloff);
}

namespace {

// One layer's renderer of the options' method at a chosen radius.
std::unique_ptr<Renderer> plainRenderer(std::shared_ptr<const LightField> light_field,
                                        const RenderOptions& options, double radius) {
    if (options.method == Method::Warp) {
        BlendSettings blend = options.blend;
        blend.window.radius = radius;
        return std::make_unique<ForwardWarper>(std::move(light_field), blend, options.rounding);
    }
    return std::make_unique<RayRenderer>(std::move(light_field), raySettingsOf(options, radius));
}

}  // namespace

std::unique_ptr<Renderer> makeRenderer(std::shared_ptr<const LightField> light_field,
                                       const RenderOptions& options,
                                       const std::vector<Camera>& views) {
    validate(options);
    require(light_field != nullptr, "light_field", "null", "no light field to render from");
    const std::vector<ParallaxLayer> layers = parallaxLayersFor(*light_field, options);
    return makeRenderer(std::move(light_field), options, views, layers);
}

std::unique_ptr<Renderer> makeRenderer(std::shared_ptr<const LightField> light_field,
                                       const RenderOptions& options,
                                       const std::vector<Camera>& views,
                                       const std::vector<ParallaxLayer>& layers) {
    validate(options);
    require(light_field != nullptr, "light_field", "null", "no light field to render from");
    const double radius = radiusFor(*light_field, views, options.blend).radius;
    const bool flagged = std::any_of(layers.begin(), layers.end(),
                                     [](const ParallaxLayer& l) { return !l.empty(); });
    if (!flagged) return plainRenderer(std::move(light_field), options, radius);
    auto geometric = std::make_shared<const LightField>(withFlags(*light_field, layers));
    auto parallax = std::make_shared<const LightField>(parallaxLightField(*light_field, layers));
    // One budget for both layers' scenes, shared in proportion to what each would build.
    const std::size_t budget =
        options.max_memory_bytes ? options.max_memory_bytes : defaultMemoryBudget();
    const double g = double(estimatedSceneBytes(*geometric));
    const double p = double(estimatedSceneBytes(*parallax));
    RenderOptions geometric_options = options, parallax_options = options;
    geometric_options.max_memory_bytes =
        std::max<std::size_t>(1, std::size_t(budget * g / (g + p)));
    parallax_options.max_memory_bytes =
        std::max<std::size_t>(1, budget - geometric_options.max_memory_bytes);
    return std::make_unique<LayeredRenderer>(
        plainRenderer(std::move(geometric), geometric_options, radius),
        plainRenderer(std::move(parallax), parallax_options, radius));
}

std::unique_ptr<tbb::global_control> threadLimit(int threads) {
    if (threads <= 0) return nullptr;
    return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                 std::size_t(threads));
}

FrameRenderer frameRenderer(RenderReport& report, std::shared_ptr<const LightField> light_field,
                            const std::vector<Camera>& views, const RenderOptions& options) {
    report.method = options.method;
    report.options = options;
    report.inputs = light_field->views.size();
    report.radius = radiusFor(*light_field, views, options.blend);
    report.radius_auto = !(options.blend.window.radius > 0);
    RenderOptions chosen = options;
    chosen.blend.window.radius = report.radius.radius;
    const std::vector<ParallaxLayer> layers =
        parallaxLayersFor(*light_field, options, &report.view_dependent);
    FrameRenderer made;
    made.layered = std::any_of(layers.begin(), layers.end(),
                               [](const ParallaxLayer& l) { return !l.empty(); });
    made.renderer = makeRenderer(std::move(light_field), chosen, views, layers);
    return made;
}

namespace {

// The rendering half of a run: the renderer made and prepared, every view rendered, inpainted
// and handed to the sink. `report` already holds what set-up measured.
void renderInto(RenderReport& report, std::shared_ptr<const LightField> light_field,
                const std::vector<Camera>& views, const RenderOptions& options,
                std::chrono::steady_clock::time_point start,
                const std::function<void(const RenderReport&)>& on_setup, const ViewSink& sink) {
    const FrameRenderer made = frameRenderer(report, std::move(light_field), views, options);
    const Renderer* renderer = made.renderer.get();
    const bool layered = made.layered;
    renderer->prepare(views);
    report.setup_seconds = secondsSince(start);
    if (on_setup) on_setup(report);

    for (std::size_t i = 0; i < views.size(); ++i) {
        const auto view_start = std::chrono::steady_clock::now();
        const double cpu_start = processCpuSeconds();
        Film film = renderer->render(views[i]);
        ViewReport view;
        view.name = views[i].name;
        view.seconds = secondsSince(view_start);
        view.cpu_seconds = processCpuSeconds() - cpu_start;
        // Filling leaves the hole mask as rendered, so holes and psnr_valid stay the renderer's.
        view.filled_pixels = options.inpaint == Inpaint::Depth ? fillHoles(film) : 0;
        view.hole_fraction = film.holeFraction();
        if (layered) view.flagged_fraction = flaggedFraction(film);
        if (sink) sink(i, views[i], film, view);
        report.views.push_back(view);
    }
    if (options.method == Method::Ray) report.ray = renderer->stats();
}

}  // namespace

namespace {

// The options' conditioning of `source`'s inputs, written into the light field `target()`
// gives: `source` itself, or a copy made the first time a view is to change.
InputConditioning condition(const LightField& source, const std::function<LightField&()>& target,
                            const RenderOptions& options) {
    InputConditioning done;
    if (options.depth_repair.mode != DepthRepair::Off) {
        const auto start = std::chrono::steady_clock::now();
        std::vector<DepthRepairResult> results = repairedDepths(source, options.depth_repair);
        for (std::size_t i = 0; i < results.size(); ++i) {
            if (results[i].stats.repaired) target().views[i].depth = std::move(results[i].depth);
            done.depth_repair.push_back(results[i].stats);
        }
        done.depth_repair_seconds = secondsSince(start);
    }
    if (options.fix_edges) done.edge_fix = fixDepthEdges(target());
    return done;
}

}  // namespace

std::shared_ptr<const LightField> inputsFor(std::shared_ptr<const LightField> light_field,
                                            const RenderOptions& options,
                                            InputConditioning* report) {
    // Copied only once a view is to change, so that inputs left as they are cost no memory.
    std::shared_ptr<LightField> changed;
    InputConditioning done = condition(
        *light_field,
        [&]() -> LightField& {
            if (!changed) changed = std::make_shared<LightField>(*light_field);
            return *changed;
        },
        options);
    if (report) *report = std::move(done);
    return changed ? std::shared_ptr<const LightField>(changed) : light_field;
}

InputConditioning conditionInputs(LightField& light_field, const RenderOptions& options) {
    return condition(
        light_field, [&]() -> LightField& { return light_field; }, options);
}

RenderReport renderViews(std::shared_ptr<const LightField> light_field,
                         const std::vector<Camera>& views, const RenderOptions& options,
                         const ViewSink& sink) {
    validate(options);
    require(light_field != nullptr, "light_field", "null", "no light field to render from");
    const auto limit = threadLimit(options.threads);
    const auto start = std::chrono::steady_clock::now();
    RenderReport report;
    light_field = inputsFor(std::move(light_field), options, &report.conditioning);
    renderInto(report, std::move(light_field), views, options, start, {}, sink);
    return report;
}

std::vector<Pose> posesOfFrames(const std::vector<Pose>& trace, FrameRange frames) {
    if (trace.empty()) return {};
    const std::size_t count = std::max<std::size_t>(frames.count, 1);
    const std::size_t end = frames.start + count;
    if (trace.size() < end) {
        throw Error("", "poses", std::to_string(trace.size()) + " poses",
                    "expected one per frame up to the last rendered one (frame " +
                        std::to_string(end - 1) + ", line " + std::to_string(end) + ")");
    }
    return {trace.begin() + long(frames.start), trace.begin() + long(end)};
}

namespace {

// The frames of a folder render, each rendered and handed to `output` (made once the first
// frame's inputs are known); the first frame's report and every frame's timing.
RenderReport renderFrames(const FolderRender& request, const RenderOptions& options,
                          std::unique_ptr<ViewOutput>& output, nlohmann::json& frame_reports) {
    const bool video = request.frames.count > 0;
    const std::size_t frames = video ? request.frames.count : 1;
    const std::vector<Pose> poses = posesOfFrames(request.poses, request.frames);
    RenderReport first;
    for (std::size_t k = 0; k < frames; ++k) {
        const auto start = std::chrono::steady_clock::now();
        RenderReport report;
        auto light_field = std::make_shared<LightField>(loadLightField(
            request.light_field, request.inputs, video ? request.frames.start + k : 0));
        report.conditioning = conditionInputs(*light_field, options);
        std::vector<Camera> views = camerasOf(request.views);
        if (!poses.empty()) {
            for (Camera& view : views) view = cameraMovedBy(view, poses[k]);
        }
        if (!output) {
            output = std::make_unique<ViewOutput>(request.out, request.views,
                                                  outputLayoutOf(request, *light_field));
        }
        const std::vector<Camera> inputs = light_field->cameras();
        const auto write = [&](std::size_t index, const Camera& view, const Film& film,
                               const ViewReport& view_report) {
            output->write(k, index, view, film);
            if (request.disk_pattern) {
                BlendSettings blend = options.blend;
                blend.window.radius = report.radius.radius;
                output->writeDiskPattern(k, view, diskPattern(view, inputs, blend.window));
            }
            if (request.on_view) request.on_view(view_report);
        };
        const auto on_setup = [&](const RenderReport& so_far) {
            fs::create_directories(request.out);
            if (request.on_setup) request.on_setup(so_far);
        };
        renderInto(report, std::move(light_field), views, options, start, on_setup, write);
        const double seconds = secondsSince(start);
        frame_reports.push_back({{"frame", request.frames.start + k},
                                 {"setup_seconds", report.setup_seconds},
                                 {"seconds", seconds}});
        if (k == 0) first = report;
        if (video && request.on_frame) request.on_frame(k, seconds);
    }
    return first;
}

}  // namespace

RenderReport renderToFolder(const FolderRender& request, const RenderOptions& options) {
    validate(options);
    // Everything that can fail on bad input happens before the output folder is touched.
    if (fs::exists(request.out) && !fs::is_directory(request.out)) {
        throw Error("", "out", request.out.string(), "exists and is not a folder");
    }
    const auto limit = threadLimit(options.threads);
    const bool folder_was_there = fs::exists(request.out);
    std::unique_ptr<ViewOutput> output;
    nlohmann::json frame_reports = nlohmann::json::array();
    RenderReport first;
    try {
        first = renderFrames(request, options, output, frame_reports);
        output->commit();
    } catch (...) {
        // A render that stops part-way (bad input in a later frame, an internal failure, an
        // interruption) leaves nothing of itself: not the views finished so far, nor the folder
        // it made.
        if (output) output->discard();
        std::error_code ignored;
        if (!folder_was_there && fs::is_empty(request.out, ignored))
            fs::remove(request.out, ignored);
        throw;
    }
    nlohmann::json json = reportObject(first);
    if (request.disk_pattern) json["debug"] = {"disk-pattern"};
    if (request.frames.count > 0) json["frames"] = frame_reports;
    writeTextAtomically(request.out / "report.json", json.dump(1) + "\n");
    return first;
}

std::string reportJson(const RenderReport& report) {
    return reportObject(report).dump(1);
}

namespace {

nlohmann::json reportObject(const RenderReport& report) {
    const RenderOptions& o = report.options;
    nlohmann::json views = nlohmann::json::array();
    for (const ViewReport& v : report.views) {
        views.push_back({{"name", v.name},
                         {"seconds", v.seconds},
                         {"cpu_seconds", v.cpu_seconds},
                         {"hole_fraction", v.hole_fraction}});
        if (o.inpaint != Inpaint::None) views.back()["filled_pixels"] = v.filled_pixels;
        if (v.flagged_fraction) views.back()["flagged_fraction"] = *v.flagged_fraction;
    }
    nlohmann::json json = {{"method", methodName(report.method)},
                           {"setup_seconds", report.setup_seconds},
                           {"falloff", falloffName(o.blend.window.falloff)},
                           {"radius", report.radius.radius},
                           {"radius_auto", report.radius_auto},
                           {"zband", o.blend.zband},
                           {"rounding", roundingName(o.rounding)},
                           {"inputs", report.inputs},
                           {"inpaint", inpaintName(o.inpaint)},
                           {"fix_edges", o.fix_edges},
                           {"debug", nlohmann::json::array()},
                           {"views", views}};
    const InputConditioning& conditioning = report.conditioning;
    if (conditioning.edge_fix) {
        json["edge_fix"] = {{"edge_pixels", conditioning.edge_fix->edge_pixels},
                            {"foreground_fixed", conditioning.edge_fix->foreground_fixed},
                            {"background_fixed", conditioning.edge_fix->background_fixed}};
    }
    nlohmann::json repair = {{"mode", depthRepairName(o.depth_repair.mode)},
                             {"seconds", conditioning.depth_repair_seconds},
                             {"inputs", nlohmann::json::array()}};
    for (const DepthRepairStats& r : conditioning.depth_repair) {
        repair["inputs"].push_back({{"name", r.input},
                                    {"edge_zone_pixels", r.edge_zone_pixels},
                                    {"ramp_pixels", r.ramp_pixels},
                                    {"ramp_share", r.rampShare()},
                                    {"steps", r.steps},
                                    {"sharp_share", r.sharpShare()},
                                    {"noise", r.noise},
                                    {"repaired", r.repaired},
                                    {"changed", r.changed},
                                    {"kept", r.kept}});
    }
    json["depth_repair"] = repair;
    const ViewDependentReport& vd = report.view_dependent;
    json["view_dependent"] = {{"mode", viewDependentName(vd.mode)},
                              {"source", vd.source},
                              {"screening_seconds", vd.screening_seconds},
                              {"analysis_seconds", vd.analysis_seconds},
                              {"screened_inputs", vd.screened.size()},
                              {"analysed_inputs", vd.analysed.size()},
                              {"flagged_fraction", vd.flagged}};
    if (report.ray) {
        const RenderStats& s = *report.ray;
        const auto perRay = [&](std::size_t n) {
            return s.rays ? double(n) / double(s.rays) : 0.0;
        };
        json["ray"] = {{"scene_builds", s.scene_builds},
                       {"surfels", s.surfels},
                       {"scene_bytes_peak", s.scene_bytes_peak},
                       {"build_seconds", s.build_seconds},
                       {"exact", report.options.exact},
                       {"rays", s.rays},
                       {"active_cameras_per_ray", perRay(s.camera_rays)},
                       {"bvh_queries_per_ray", perRay(s.bvh_queries)},
                       {"gathered_per_ray", perRay(s.gathered)}};
    }
    return json;
}

}  // namespace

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

}  // namespace odibr
