// odibr_render_bench: time beside error for odibr's renderers.
//
//   table   per setting (ray, warp, ...) on a light field with ground truth: setup seconds
//           (loading and scene builds), seconds per view, trace-only seconds per view, Mrays/s,
//           active cameras per ray, peak RSS and psnr_valid / holes against the truth, with
//           the ratios render/trace-only and ray/warp. Every setting runs in a process of its
//           own, so that its peak RSS is its own.
//   scale   the same table on synthetic rigs rendered in memory: 42 × 512² cameras rendering
//           1024² views, and 162 × 1024² cameras under a memory budget.
//   matrix  speed versus error: method × fall-off × radius × rounding at the rig centre, the
//           four directions at the centre, the number of input cameras per view, and views on
//           rings inside the rig on a synthetic scene; CSV, markdown, JSON and SVG plots.

#include <spawn.h>
#include <sys/wait.h>
#include <tbb/global_control.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>

#include "bench_support.h"
#include "odibr/error.h"
#include "odibr/rig.h"
#include "options.h"

extern char** environ;

namespace odibr::bench {
namespace {

namespace fs = std::filesystem;
using cli::parseFalloff;
using cli::parseMemorySize;
using cli::parseRounding;
using nlohmann::json;

constexpr double kMiB = 1024.0 * 1024.0;

// --- Sources -----------------------------------------------------------------------------------

// Where a run's light field and truth come from: a folder, or a synthetic scene and rig.
struct SourceArgs {
    std::string light_field, gt;
    std::string scene;  // synthetic when set
    std::string rig = "icosphere:2:0.4";
    int res = 512, view_res = 1024, samples = 1;
    double fov = 110, view_fov = 90;
    std::string views = "centre";  // synthetic truth: centre (four directions) | front
    std::string label;

    void addTo(CLI::App& app) {
        app.add_option("--lf", light_field,
                       "Light field folder (default: $ODIBR_BENCH_LIGHTFIELD, else "
                       "../shared/data/classroom_ico42_256, else data/classroom_front)");
        app.add_option("--gt", gt, "Ground-truth light field (default: LF/gt)");
        app.add_option("--label", label, "Short name of the source in tables");
    }
    void addSynthTo(CLI::App& app) {
        app.add_option("--scene", scene, "Synthetic scene instead of --lf: plane | room | ...");
        app.add_option("--rig", rig, "Synthetic rig spec")->capture_default_str();
        app.add_option("--res", res, "Synthetic input resolution")->capture_default_str();
        app.add_option("--fov", fov, "Synthetic input field of view (degrees)")
            ->capture_default_str();
        app.add_option("--view-res", view_res, "Synthetic view resolution")->capture_default_str();
        app.add_option("--view-fov", view_fov, "Synthetic view field of view (degrees)")
            ->capture_default_str();
        app.add_option("--views", views, "Synthetic truth views: centre | front")
            ->capture_default_str();
        app.add_option("--samples", samples, "Synthetic colour samples per pixel and axis")
            ->capture_default_str();
    }
    [[nodiscard]] std::vector<std::string> argv() const {
        std::vector<std::string> a;
        if (!scene.empty()) {
            a = {"--scene",    scene,
                 "--rig",      rig,
                 "--res",      std::to_string(res),
                 "--fov",      std::to_string(fov),
                 "--view-res", std::to_string(view_res),
                 "--view-fov", std::to_string(view_fov),
                 "--views",    views,
                 "--samples",  std::to_string(samples)};
        } else {
            if (!light_field.empty()) a.insert(a.end(), {"--lf", light_field});
            if (!gt.empty()) a.insert(a.end(), {"--gt", gt});
        }
        if (!label.empty()) a.insert(a.end(), {"--label", label});
        return a;
    }
};

fs::path defaultLightField() {
    return findLightField("ODIBR_BENCH_LIGHTFIELD",
                          {"../shared/data/classroom_ico42_256", "data/classroom_front"});
}

struct Loaded {
    LightField light_field;
    LightField truth;  // ground-truth views; empty when there are none
    std::vector<Camera> views;
    double load_seconds = 0;   // inputs (synthetic: rendering them)
    double truth_seconds = 0;  // ground truth (not part of any setup)
    std::string description, label;
    std::string input_resolution;

    [[nodiscard]] std::vector<const View*> truths() const {
        std::vector<const View*> out;
        for (std::size_t i = 0; i < views.size(); ++i) {
            out.push_back(i < truth.views.size() ? &truth.views[i] : nullptr);
        }
        return out;
    }
};

std::string resolutionOf(const LightField& lf) {
    if (lf.views.empty()) return "-";
    const Camera& c = lf.views.front().camera();
    return std::to_string(c.width) + "x" + std::to_string(c.height);
}

CameraSettings perspective(int res, double fov) {
    CameraSettings s;
    s.width = s.height = res;
    s.fov_deg = fov;
    return s;
}

Loaded loadSource(const SourceArgs& a) {
    Loaded out;
    if (a.scene.empty()) {
        const fs::path dir = a.light_field.empty() ? defaultLightField() : fs::path(a.light_field);
        Stopwatch load;
        out.light_field = loadLightField(dir);
        out.load_seconds = load.seconds();
        const auto gt = a.gt.empty() ? gtFolderOf(dir) : std::optional<fs::path>(a.gt);
        if (gt) {
            Stopwatch truth;
            out.truth = loadLightField(*gt);
            out.truth_seconds = truth.seconds();
            out.views = out.truth.cameras();
        } else {
            Camera view = out.light_field.views.front().camera();
            view.name = "centre";
            view.C = rigCentre(out.light_field.cameras());
            out.views = {view};
        }
        out.description = dir.string();
        out.label = a.label.empty() ? dir.lexically_normal().filename().string() : a.label;
        if (out.label.empty()) out.label = dir.lexically_normal().parent_path().filename().string();
    } else {
        const SynthScene scene = makeScene(a.scene);
        const RigSpec spec = parseRigSpec(a.rig, "--rig");
        const std::vector<Camera> rig = makeRig(spec, perspective(a.res, a.fov));
        std::printf("synthesizing %zu x %dx%d inputs of scene %s ...\n", rig.size(), a.res, a.res,
                    a.scene.c_str());
        std::fflush(stdout);
        Stopwatch load;
        out.light_field = synthesizeLightField(scene, rig, a.samples, "synth " + a.scene);
        out.load_seconds = load.seconds();
        std::vector<Camera> views =
            centreViews(rigCentre(rig), perspective(a.view_res, a.view_fov));
        if (a.views == "front") {
            views.resize(1);
        } else if (a.views != "centre") {
            throw Error("", "--views", a.views, "expected centre or front");
        }
        Stopwatch truth;
        out.truth = synthesizeLightField(scene, views, a.samples, "synth truth");
        out.truth_seconds = truth.seconds();
        out.views = views;
        char text[256];
        std::snprintf(text, sizeof text,
                      "synthetic %s, %s (%zu cameras, %dx%d, %g deg), views %dx%d %g deg",
                      a.scene.c_str(), rigSpecText(spec).c_str(), rig.size(), a.res, a.res, a.fov,
                      a.view_res, a.view_res, a.view_fov);
        out.description = text;
        out.label = a.label.empty() ? a.scene + " " + std::to_string(rig.size()) + "x" +
                                          std::to_string(a.res) + "²"
                                    : a.label;
    }
    out.input_resolution = resolutionOf(out.light_field);
    return out;
}

// --- One setting in a process of its own -------------------------------------------------------

struct RunArgs {
    SourceArgs source;
    std::string setting = "ray", json_file, max_memory;
    int repeats = 3;
};

json runOne(const RunArgs& a) {
    const Setting setting = parseSetting(a.setting);
    const Loaded data = loadSource(a.source);
    RunOptions options;
    options.repeats = a.repeats;
    options.max_memory_bytes = parseMemorySize(a.max_memory);
    const SettingRun run =
        setting.inputs > 0
            ? runSettingPerView(data.light_field, data.views, data.truths(), setting, options)
            : runSetting(data.light_field, data.views, data.truths(), setting, options);
    json j = toJson(run);
    j["source"] = data.description;
    j["label"] = data.label;
    j["input_cameras"] = data.light_field.views.size();
    j["input_resolution"] = data.input_resolution;
    j["load_seconds"] = data.load_seconds;
    j["truth_seconds"] = data.truth_seconds;
    j["setup_seconds"] = data.load_seconds + run.radius_seconds + run.build_seconds;
    j["light_field_bytes"] = lightFieldBytes(data.light_field);
    j["truth_bytes"] = lightFieldBytes(data.truth);
    j["memory_budget_bytes"] =
        options.max_memory_bytes ? options.max_memory_bytes : defaultMemoryBudget();
    j["memory_budget_given"] = options.max_memory_bytes > 0;
    j["peak_rss_bytes"] = peakRssBytes();
    j["repeats"] = a.repeats;
    j["machine"] = toJson(machineInfo());
    return j;
}

fs::path selfExecutable() {
    return fs::read_symlink("/proc/self/exe");
}

// Runs this program with `args` and returns the JSON it wrote.
json spawnRun(const std::vector<std::string>& args, const fs::path& json_file) {
    const std::string exe = selfExecutable().string();
    std::vector<std::string> all = {exe};
    all.insert(all.end(), args.begin(), args.end());
    all.insert(all.end(), {"--json", json_file.string()});
    std::vector<char*> argv;
    for (std::string& s : all) argv.push_back(s.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
        throw std::runtime_error("cannot start " + exe);
    }
    int status = 0;
    if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        std::string command;
        for (std::size_t k = 1; k < all.size(); ++k) command += " " + all[k];
        throw std::runtime_error("run failed:" + command);
    }
    std::ifstream in(json_file);
    return json::parse(in);
}

// --- The report table --------------------------------------------------------------------------

double num(const json& j, const char* key) {
    const auto it = j.find(key);
    return it == j.end() || !it->is_number() ? std::nan("") : it->get<double>();
}
double mean(const json& j, const char* key) {
    const auto it = j.find(key);
    return it == j.end() || !it->is_object() ? std::nan("") : num(*it, "mean");
}

struct Derived {
    double s_per_view, trace_per_view, render_over_trace, mrays, mqueries, ns_per_query_core;
    double bytes_per_surfel, view_pixels;
    double cpu_per_view, cpu_render_over_trace, cpu_ns_per_query, cpu_share;
};

Derived derive(const json& r) {
    Derived d{};
    d.s_per_view = num(r, "seconds_per_view");
    d.trace_per_view = num(r, "trace_seconds_per_view");
    d.render_over_trace = d.s_per_view / d.trace_per_view;
    double pixels = 0, trace_total = 0, wall = 0, cpu = 0, trace_cpu = 0;
    for (const json& v : r["views"]) {
        pixels += num(v, "pixels");
        trace_total += num(v, "trace_seconds");
        wall += num(v, "seconds");
        cpu += num(v, "cpu_seconds");
        trace_cpu += num(v, "trace_cpu_seconds");
    }
    const double view_count = double(std::max<std::size_t>(r["views"].size(), 1));
    d.cpu_per_view = cpu / view_count;
    d.cpu_render_over_trace = cpu / trace_cpu;
    d.cpu_share = cpu / (wall * num(r, "threads"));
    d.view_pixels = r["views"].empty() ? 0 : pixels / double(r["views"].size());
    d.mrays = d.view_pixels / d.s_per_view / 1e6;
    const double queries = num(r, "queries");
    d.mqueries = queries / trace_total / 1e6;
    d.ns_per_query_core = trace_total * num(r, "threads") * 1e9 / queries;
    d.cpu_ns_per_query = trace_cpu * 1e9 / queries;
    const double surfels = num(r, "surfels");
    // Per-surfel memory holds only when no scene was evicted: the default budget is far
    // larger than the scenes of these views.
    d.bytes_per_surfel = r.value("memory_budget_given", false) || !(surfels > 0)
                             ? std::nan("")
                             : num(r, "scene_bytes_peak") / surfels;
    return d;
}

std::string optionOf(const json& r) {
    if (r.value("method", "") == "ray") return "edge " + std::to_string(r.value("edge_samples", 3));
    return r.value("rounding", "");
}

struct Report {
    std::string markdown, csv;
    json data;
};

Report reportTable(const std::vector<json>& runs, const std::string& title,
                   const std::vector<std::string>& context) {
    const std::vector<std::string> csv_header = {"source",
                                                 "inputs",
                                                 "input_res",
                                                 "views",
                                                 "view_px",
                                                 "method",
                                                 "falloff",
                                                 "radius_setting",
                                                 "radius_m",
                                                 "option",
                                                 "load_s",
                                                 "build_s",
                                                 "setup_s",
                                                 "s_per_view",
                                                 "trace_s_per_view",
                                                 "render_over_trace",
                                                 "mrays_per_s",
                                                 "mqueries_per_s",
                                                 "ns_per_query_core",
                                                 "cpu_s_per_view",
                                                 "cpu_render_over_trace",
                                                 "cpu_ns_per_query",
                                                 "cpu_share",
                                                 "active_cams_per_ray",
                                                 "bytes_per_surfel",
                                                 "surfels",
                                                 "scene_mib_peak",
                                                 "budget_mib",
                                                 "lf_mib",
                                                 "peak_rss_mib",
                                                 "psnr_valid",
                                                 "psnr",
                                                 "hole_pct",
                                                 "ssim",
                                                 "depth_rel_median_pct"};
    const std::vector<std::string> md_header = {
        "source",     "setting",      "radius m",     "load s",           "build s",
        "s/view",     "trace s/view", "render/trace", "CPU render/trace", "Mrays/s",
        "Mqueries/s", "CPU ns/query", "CPU share",    "cams/ray",         "B/surfel",
        "scene MiB",  "peak RSS MiB", "psnr_valid",   "holes %",          "ssim"};
    std::vector<std::vector<std::string>> csv_rows, md_rows;
    for (const json& r : runs) {
        const Derived d = derive(r);
        const bool ray = r.value("method", "") == "ray";
        const std::string setting = r.value("setting", "");
        csv_rows.push_back({r.value("label", ""),
                            std::to_string(r.value("input_cameras", 0)),
                            r.value("input_resolution", ""),
                            std::to_string(r["views"].size()),
                            fixed(d.view_pixels, 0),
                            r.value("method", ""),
                            r.value("falloff", ""),
                            r.value("radius_setting", ""),
                            fixed(num(r, "radius"), 4),
                            optionOf(r),
                            fixed(num(r, "load_seconds"), 3),
                            fixed(num(r, "build_seconds"), 3),
                            fixed(num(r, "setup_seconds"), 3),
                            fixed(d.s_per_view, 4),
                            fixed(d.trace_per_view, 4),
                            fixed(d.render_over_trace, 3),
                            fixed(d.mrays, 3),
                            fixed(d.mqueries, 3),
                            fixed(d.ns_per_query_core, 1),
                            fixed(d.cpu_per_view, 4),
                            fixed(d.cpu_render_over_trace, 3),
                            fixed(d.cpu_ns_per_query, 1),
                            fixed(d.cpu_share, 3),
                            fixed(num(r, "active_cameras_per_ray"), 3),
                            fixed(d.bytes_per_surfel, 1),
                            fixed(num(r, "surfels"), 0),
                            fixed(num(r, "scene_bytes_peak") / kMiB, 1),
                            fixed(num(r, "memory_budget_bytes") / kMiB, 0),
                            fixed(num(r, "light_field_bytes") / kMiB, 1),
                            fixed(num(r, "peak_rss_bytes") / kMiB, 1),
                            fixed(mean(r, "psnr_valid"), 3),
                            fixed(mean(r, "psnr"), 3),
                            fixed(100 * mean(r, "hole_fraction"), 3),
                            fixed(mean(r, "ssim"), 4),
                            fixed(100 * mean(r, "depth_rel_median"), 4)});
        md_rows.push_back({r.value("label", ""),
                           "`" + setting + "`",
                           fixed(num(r, "radius"), 4),
                           fixed(num(r, "load_seconds"), 2),
                           fixed(num(r, "build_seconds"), 2),
                           fixed(d.s_per_view, 3),
                           ray ? fixed(d.trace_per_view, 3) : "-",
                           ray ? fixed(d.render_over_trace, 2) : "-",
                           ray ? fixed(d.cpu_render_over_trace, 2) : "-",
                           fixed(d.mrays, 2),
                           ray ? fixed(d.mqueries, 2) : "-",
                           ray ? fixed(d.cpu_ns_per_query, 0) : "-",
                           fixed(d.cpu_share, 2),
                           ray ? fixed(num(r, "active_cameras_per_ray"), 2) : "-",
                           ray ? fixed(d.bytes_per_surfel, 1) : "-",
                           ray ? fixed(num(r, "scene_bytes_peak") / kMiB, 0) : "-",
                           fixed(num(r, "peak_rss_bytes") / kMiB, 0),
                           fixed(mean(r, "psnr_valid"), 2),
                           fixed(100 * mean(r, "hole_fraction"), 2),
                           fixed(mean(r, "ssim"), 4)});
    }

    // Ray against warp with the same fall-off, radius setting and inputs on the same source.
    json ratios = json::array();
    std::vector<std::vector<std::string>> ratio_rows;
    for (const json& r : runs) {
        if (r.value("method", "") != "ray") continue;
        for (const json& w : runs) {
            if (w.value("method", "") != "warp" || w.value("label", "") != r.value("label", "") ||
                w.value("falloff", "") != r.value("falloff", "") ||
                w.value("radius_setting", "") != r.value("radius_setting", "") ||
                w.value("inputs", 0) != r.value("inputs", 0)) {
                continue;
            }
            const Derived dr = derive(r), dw = derive(w);
            json q = {{"source", r.value("label", "")},
                      {"ray", r.value("setting", "")},
                      {"warp", w.value("setting", "")},
                      {"time_ray_over_warp", dr.s_per_view / dw.s_per_view},
                      {"setup_ray_over_warp", num(r, "setup_seconds") / num(w, "setup_seconds")},
                      {"psnr_valid_ray_minus_warp", mean(r, "psnr_valid") - mean(w, "psnr_valid")},
                      {"psnr_ray_minus_warp", mean(r, "psnr") - mean(w, "psnr")},
                      {"holes_pct_ray_minus_warp",
                       100 * (mean(r, "hole_fraction") - mean(w, "hole_fraction"))}};
            ratio_rows.push_back(
                {r.value("label", ""), "`" + r.value("setting", "") + "`",
                 "`" + w.value("setting", "") + "`", fixed(dr.render_over_trace, 2),
                 fixed(dr.s_per_view / dw.s_per_view, 2),
                 fixed(num(r, "setup_seconds") / num(w, "setup_seconds"), 2),
                 fixed(mean(r, "psnr_valid") - mean(w, "psnr_valid"), 2),
                 fixed(mean(r, "psnr") - mean(w, "psnr"), 2),
                 fixed(100 * (mean(r, "hole_fraction") - mean(w, "hole_fraction")), 2)});
            ratios.push_back(std::move(q));
        }
    }

    Report out;
    std::string md = "# " + title + "\n\n";
    for (const std::string& line : context) md += line + "  \n";
    md += "\n" + markdownTable(md_header, md_rows);
    if (!ratio_rows.empty()) {
        md += "\n## Ratios (same source, fall-off, radius setting and inputs)\n\n";
        md += markdownTable({"source", "ray", "warp", "ray render/trace", "time ray/warp",
                             "setup ray/warp", "Δ psnr_valid dB", "Δ psnr dB", "Δ holes pp"},
                            ratio_rows);
    }
    md +=
        "\nColumns: load = reading (or synthesizing) the inputs; build = renderer set-up and "
        "surfel scene builds for every view (prepare()); s/view and trace s/view = mean over "
        "the views of the fastest of the repeats of render() and traceOnly() (the first-hit "
        "queries alone); render/trace = their ratio; Mrays/s = view pixels per second of "
        "render(); Mqueries/s = first-hit queries (rays × active cameras) per second of "
        "traceOnly(); CPU ns/query = CPU time (all threads) of traceOnly() per query, the cost "
        "of one first-hit query on one core, far steadier than wall time on a shared machine; "
        "CPU render/trace = the ratio in CPU time; CPU share = CPU time of render() over "
        "wall time × threads (below 1: the cores were shared or idle); cams/ray = active "
        "cameras per primary ray; B/surfel = scene bytes (surfel buffers and BVH) per surfel; "
        "peak RSS = the run's process (getrusage); psnr_valid = PSNR on 8-bit sRGB with holes "
        "excluded, mean over the views; Δ = ray − warp.\n";
    out.markdown = md;
    out.csv = csvTable(csv_header, csv_rows);
    out.data = {{"title", title}, {"runs", runs}, {"ratios", ratios}};
    return out;
}

void writeReport(const fs::path& dir, const std::string& stem, const Report& report,
                 const json& extra) {
    json data = report.data;
    data.update(extra);
    writeText(dir / (stem + ".md"), report.markdown);
    writeText(dir / (stem + ".csv"), report.csv);
    writeText(dir / (stem + ".json"), data.dump(1) + "\n");
    std::cout << "\n"
              << report.markdown << "\nwritten: " << (dir / stem).string() << ".{md,csv,json}\n";
}

std::string commandLine(int argc, char** argv) {
    std::string text = "odibr_render_bench";
    for (int k = 1; k < argc; ++k) text += std::string(" ") + argv[k];
    return text;
}

// --- table -------------------------------------------------------------------------------------

struct TableArgs {
    SourceArgs source;
    std::string settings =
        "ray:gaussian:auto,ray:gaussian:auto:edge=1,ray:linear:auto,warp:gaussian:auto:hybrid,"
        "warp:linear:auto:hybrid";
    std::string out = "bench-results", max_memory;
    int repeats = 3;
};

int runTable(const TableArgs& a, int threads, const std::string& command) {
    for (const std::string& s : splitList(a.settings)) (void)parseSetting(s);  // fail early
    SourceArgs source = a.source;
    if (source.light_field.empty() && source.scene.empty()) {
        source.light_field = defaultLightField().string();
    }
    if (!source.light_field.empty()) {  // bad input fails here, not in every run
        (void)readCameraList(cameraFileOf(source.light_field));
    }
    const fs::path out(a.out);
    fs::create_directories(out / ".runs");
    std::vector<json> runs;
    int k = 0;
    for (const std::string& s : splitList(a.settings)) {
        std::vector<std::string> args = {"run",
                                         "--setting",
                                         s,
                                         "--repeats",
                                         std::to_string(a.repeats),
                                         "--threads",
                                         std::to_string(threads)};
        if (!a.max_memory.empty()) args.insert(args.end(), {"--max-memory", a.max_memory});
        const std::vector<std::string> src = source.argv();
        args.insert(args.end(), src.begin(), src.end());
        runs.push_back(spawnRun(args, out / ".runs" / (std::to_string(k++) + ".json")));
    }
    fs::remove_all(out / ".runs");
    const MachineInfo machine = machineInfo();
    const json& first = runs.front();
    const Report report = reportTable(
        runs, "Render benchmark: " + first.value("label", ""),
        {"Machine: " + machineLine(machine),
         "Light field: `" + first.value("source", "") + "` (" +
             std::to_string(first.value("input_cameras", 0)) + " inputs, " +
             first.value("input_resolution", "") + "), " + std::to_string(first["views"].size()) +
             " ground-truth views, fastest of " + std::to_string(a.repeats) + " repeats",
         "Command: `" + command + "`"});
    writeReport(out, "render_bench", report, {{"machine", toJson(machine)}, {"command", command}});
    return 0;
}

// --- scale -------------------------------------------------------------------------------------

struct ScaleArgs {
    std::string scene = "room", out = "bench-results", large_max_memory;
    std::string small_settings =
        "ray:gaussian:auto,ray:gaussian:auto:edge=1,ray:gaussian:0.75x,warp:gaussian:auto:hybrid";
    std::string large_settings = "ray:gaussian:auto";
    std::string views = "centre", large_views = "front";
    int samples = 1, repeats = 3, large_repeats = 1;
    bool skip_large = false;
};

int runScale(const ScaleArgs& a, int threads, const std::string& command) {
    struct Scenario {
        SourceArgs source;
        std::string settings, max_memory;
        int repeats;
    };
    std::vector<Scenario> scenarios;
    SourceArgs small;
    small.scene = a.scene;
    small.rig = "icosphere:2:0.4";
    small.res = 512;
    small.view_res = 1024;
    small.views = a.views;
    small.samples = a.samples;
    scenarios.push_back({small, a.small_settings, "", a.repeats});
    if (!a.skip_large) {
        SourceArgs large = small;
        large.rig = "icosphere:3:0.4";
        large.res = 1024;
        large.views = a.large_views;
        scenarios.push_back({large, a.large_settings, a.large_max_memory, a.large_repeats});
    }
    const fs::path out(a.out);
    fs::create_directories(out / ".runs");
    std::vector<json> runs;
    int k = 0;
    for (const Scenario& sc : scenarios) {
        for (const std::string& s : splitList(sc.settings)) {
            std::vector<std::string> args = {"run",
                                             "--setting",
                                             s,
                                             "--repeats",
                                             std::to_string(sc.repeats),
                                             "--threads",
                                             std::to_string(threads)};
            if (!sc.max_memory.empty()) args.insert(args.end(), {"--max-memory", sc.max_memory});
            const std::vector<std::string> src = sc.source.argv();
            args.insert(args.end(), src.begin(), src.end());
            runs.push_back(spawnRun(args, out / ".runs" / (std::to_string(k++) + ".json")));
        }
    }
    fs::remove_all(out / ".runs");

    // The memory-budget check of every ray run.
    std::vector<std::vector<std::string>> budget_rows;
    json checks = json::array();
    for (const json& r : runs) {
        if (r.value("method", "") != "ray") continue;
        const double budget = num(r, "memory_budget_bytes"), scenes = num(r, "scene_bytes_peak");
        const double rss = num(r, "peak_rss_bytes");
        const double images = num(r, "light_field_bytes") + num(r, "truth_bytes");
        const bool within = scenes <= budget && rss - images <= budget;
        checks.push_back({{"source", r.value("label", "")},
                          {"setting", r.value("setting", "")},
                          {"budget_bytes", budget},
                          {"scene_bytes_peak", scenes},
                          {"peak_rss_bytes", rss},
                          {"image_bytes", images},
                          {"within_budget", within}});
        budget_rows.push_back(
            {r.value("label", ""), "`" + r.value("setting", "") + "`",
             fixed(budget / kMiB, 0) + (r.value("memory_budget_given", false) ? "" : " (default)"),
             fixed(scenes / kMiB, 0), std::to_string(r.value("scene_builds", 0)),
             fixed(images / kMiB, 0), fixed(rss / kMiB, 0), fixed((rss - images) / kMiB, 0),
             within ? "yes" : "NO"});
    }
    const MachineInfo machine = machineInfo();
    Report report = reportTable(
        runs, "Render benchmark at scale (synthetic rigs)",
        {"Machine: " + machineLine(machine),
         "Inputs and ground truth rendered in memory by the synthetic truth source (scene " +
             a.scene + ", " + std::to_string(a.samples) + "x" + std::to_string(a.samples) +
             " samples per pixel, colour through 8-bit sRGB), outward icosphere rigs of radius "
             "0.4 m, 110° inputs, 1024² views of 90° at the rig centre; fastest of " +
             std::to_string(a.repeats) +
             " repeats (162-camera rig: " + std::to_string(a.large_repeats) + ")",
         "Command: `" + command + "`"});
    report.markdown +=
        "\n## Memory budget\n\n" +
        markdownTable({"source", "setting", "budget MiB", "scene peak MiB", "scene builds",
                       "images MiB", "peak RSS MiB", "RSS − images MiB", "within budget"},
                      budget_rows) +
        "\nWithin budget: the resident surfel scenes never exceeded the budget, and the peak RSS "
        "less the input and truth images stayed below it.\n";
    writeReport(out, "scale_bench", report,
                {{"machine", toJson(machine)}, {"command", command}, {"budget_checks", checks}});
    return 0;
}

// --- matrix ------------------------------------------------------------------------------------

struct MatrixArgs {
    SourceArgs source;
    std::string out = "bench-results/speed_vs_error";
    std::string radii = "auto,0.625x,0.75x,1x,1.5x,2x,3x";
    std::string roundings = "nearest,four,hybrid";
    std::string inputs = "4,8,16";
    std::string rings_scene = "room", rings_rig = "icosphere:2:0.4";
    int rings_res = 256, rings_samples = 2;
    double rings_fov = 110;
    double max_holes = 0.01, tolerance_db = 0.25;
    int repeats = 1;
};

struct MatrixRow {
    std::string protocol;  // centre | inputs | rings
    std::string group;     // ring name for rings
    SettingRun run;
    std::vector<std::size_t> view_subset;  // indices into run.views (empty: all)

    [[nodiscard]] std::vector<const ViewRun*> views() const {
        std::vector<const ViewRun*> out;
        if (view_subset.empty()) {
            for (const ViewRun& v : run.views) out.push_back(&v);
        } else {
            for (std::size_t i : view_subset) out.push_back(&run.views[i]);
        }
        return out;
    }
    [[nodiscard]] MeanStd figure(double Quality::*member) const {
        std::vector<double> values;
        for (const ViewRun* v : views()) {
            if (v->quality && std::isfinite((*v->quality).*member)) {
                values.push_back((*v->quality).*member);
            }
        }
        return meanStd(values);
    }
    [[nodiscard]] double secondsPerView() const {
        double sum = 0;
        const auto vs = views();
        for (const ViewRun* v : vs) sum += v->seconds;
        return vs.empty() ? std::nan("") : sum / double(vs.size());
    }
    [[nodiscard]] double cpuSecondsPerView() const {
        double sum = 0;
        const auto vs = views();
        for (const ViewRun* v : vs) sum += v->cpu_seconds;
        return vs.empty() ? std::nan("") : sum / double(vs.size());
    }
    [[nodiscard]] double setupSeconds() const { return run.radius_seconds + run.build_seconds; }
    [[nodiscard]] std::string settingLabel() const {
        const Setting& s = run.setting;
        std::string t = s.method + " " + falloffName(s.falloff) + " " + s.radiusText();
        if (!s.isRay()) t += std::string(" ") + roundingName(s.rounding);
        return t;
    }
};

std::vector<Setting> matrixSettings(const MatrixArgs& a) {
    std::vector<Setting> out;
    for (const char* method : {"ray", "warp"}) {
        for (Falloff falloff : {Falloff::Gaussian, Falloff::Linear}) {
            for (const std::string& radius : splitList(a.radii)) {
                const std::string base =
                    std::string(method) + ":" + falloffName(falloff) + ":" + radius;
                if (std::string(method) == "ray") {
                    out.push_back(parseSetting(base));
                } else {
                    for (const std::string& r : splitList(a.roundings)) {
                        out.push_back(parseSetting(base + ":" + r));
                    }
                }
            }
        }
    }
    return out;
}

// The 34 positions of the rings protocol: the rig centre and, on each ring radius, 11 points
// over a quarter of the sphere (y ≥ 0, z ≥ 0): 5 at elevation 0° (azimuth 0–180° in 45° steps),
// 4 at 35° (0–180° in 60° steps) and 2 at 70° (0° and 180°).
std::vector<Camera> ringCameras(const Vec3d& centre, const CameraSettings& settings,
                                std::vector<std::string>& ring_of) {
    std::vector<Camera> views;
    const Mat3d front = rotationLookingAlong(Vec3d::UnitX());
    views.push_back(makeCamera(settings, "centre", centre, front));
    ring_of.push_back("centre");
    const std::pair<int, std::vector<int>> layers[] = {
        {0, {0, 45, 90, 135, 180}}, {35, {0, 60, 120, 180}}, {70, {0, 180}}};
    for (int cm : {10, 20, 30}) {
        for (const auto& [elevation, azimuths] : layers) {
            for (int azimuth : azimuths) {
                const double e = radians(elevation), az = radians(azimuth), r = cm / 100.0;
                const Vec3d offset(r * std::cos(e) * std::cos(az), r * std::cos(e) * std::sin(az),
                                   r * std::sin(e));
                char name[48];
                std::snprintf(name, sizeof name, "ring%02d_el%02d_az%03d", cm, elevation, azimuth);
                views.push_back(makeCamera(settings, name, centre + offset, front));
                ring_of.push_back("ring " + std::to_string(cm) + " cm");
            }
        }
    }
    return views;
}

// Rows on the Pareto front of (seconds per view ↓, psnr_valid ↑).
std::vector<const MatrixRow*> paretoFront(const std::vector<const MatrixRow*>& rows) {
    std::vector<const MatrixRow*> front;
    for (const MatrixRow* r : rows) {
        const double t = r->cpuSecondsPerView(), p = r->figure(&Quality::psnr_valid).mean;
        bool dominated = false;
        for (const MatrixRow* o : rows) {
            const double to = o->cpuSecondsPerView(), po = o->figure(&Quality::psnr_valid).mean;
            if (o != r && to <= t && po >= p && (to < t || po > p)) dominated = true;
        }
        if (!dominated) front.push_back(r);
    }
    std::sort(front.begin(), front.end(), [](const MatrixRow* x, const MatrixRow* y) {
        return x->cpuSecondsPerView() < y->cpuSecondsPerView();
    });
    return front;
}

int runMatrix(const MatrixArgs& a, const std::string& command) {
    const MachineInfo machine = machineInfo();
    const Loaded data = loadSource(a.source);
    if (data.truth.views.empty()) {
        throw Error(data.description, "gt", "", "the matrix needs ground-truth views (DIR/gt)");
    }
    const std::vector<const View*> truths = data.truths();
    const std::vector<Camera> inputs = data.light_field.cameras();
    const Vec3d centre = rigCentre(inputs);
    std::vector<std::size_t> centre_idx = centreViewIndices(data.views, centre);
    std::string centre_note;
    if (centre_idx.empty()) {
        centre_note = "no ground-truth view lies at the rig centre; every view is used";
        for (std::size_t i = 0; i < data.views.size(); ++i) centre_idx.push_back(i);
    }
    std::vector<Camera> centre_views;
    std::vector<const View*> centre_truths;
    for (std::size_t i : centre_idx) {
        centre_views.push_back(data.views[i]);
        centre_truths.push_back(truths[i]);
    }
    RunOptions options;
    options.repeats = a.repeats;
    options.trace = false;
    std::vector<MatrixRow> rows;
    const auto progress = [](const MatrixRow& row) {
        std::printf(
            "  %-7s %-10s %-34s radius %.4f  %8.4f s/view  psnr_valid %7.3f  holes %6.3f %%\n",
            row.protocol.c_str(), row.group.c_str(), row.run.setting.text().c_str(),
            row.run.radius.radius, row.secondsPerView(), row.figure(&Quality::psnr_valid).mean,
            100 * row.figure(&Quality::hole_fraction).mean);
        std::fflush(stdout);
    };

    // Fall-off × radius × rounding at the rig centre.
    std::printf("centre views: %zu; median input spacing %.4f m\n", centre_views.size(),
                medianNeighbourSpacing(inputs));
    for (const Setting& s : matrixSettings(a)) {
        rows.push_back({"centre",
                        "",
                        runSetting(data.light_field, centre_views, centre_truths, s, options),
                        {}});
        progress(rows.back());
    }
    // The number of inputs per view, on every ground-truth view.
    std::vector<std::string> input_counts = splitList(a.inputs);
    input_counts.push_back("all");
    for (const char* method : {"ray", "warp"}) {
        for (const std::string& n : input_counts) {
            Setting s = parseSetting(std::string(method) + ":gaussian:auto");
            if (n != "all") s.inputs = std::size_t(std::stoul(n));
            const bool subset = s.inputs > 0 && s.inputs < inputs.size();
            if (n != "all" && !subset) continue;
            rows.push_back(
                {"inputs",
                 n,
                 subset ? runSettingPerView(data.light_field, data.views, truths, s, options)
                        : runSetting(data.light_field, data.views, truths, s, options),
                 {}});
            progress(rows.back());
        }
    }
    // Views on rings inside the rig with one fixed rotation, on a synthetic scene.
    std::string rings_note, rings_description;
    std::vector<std::string> ring_of;
    if (a.rings_scene == "none") {
        rings_note = "skipped (--rings-scene none)";
    } else {
        const SynthScene scene = makeScene(a.rings_scene);
        const RigSpec spec = parseRigSpec(a.rings_rig, "--rings-rig");
        const CameraSettings cs = perspective(a.rings_res, a.rings_fov);
        const std::vector<Camera> rig = makeRig(spec, cs);
        std::printf("rings: synthesizing %zu inputs of scene %s ...\n", rig.size(),
                    a.rings_scene.c_str());
        std::fflush(stdout);
        const LightField lf = synthesizeLightField(scene, rig, a.rings_samples, a.rings_scene);
        const std::vector<Camera> views = ringCameras(rigCentre(rig), cs, ring_of);
        const LightField truth = synthesizeLightField(scene, views, a.rings_samples, "truth");
        std::vector<const View*> ring_truths;
        for (const View& v : truth.views) ring_truths.push_back(&v);
        char text[256];
        std::snprintf(text, sizeof text,
                      "synthetic scene %s, rig %s (%zu cameras, %dx%d, %g deg), %zu views looking "
                      "+X, %dx%d samples per pixel",
                      a.rings_scene.c_str(), rigSpecText(spec).c_str(), rig.size(), a.rings_res,
                      a.rings_res, a.rings_fov, views.size(), a.rings_samples, a.rings_samples);
        rings_description = text;
        for (const char* s : {"ray:gaussian:auto", "warp:gaussian:auto:hybrid"}) {
            const SettingRun run = runSetting(lf, views, ring_truths, parseSetting(s), options);
            std::set<std::string> groups(ring_of.begin(), ring_of.end());
            rows.push_back({"rings", "all", run, {}});
            progress(rows.back());
            for (const std::string& g : groups) {
                MatrixRow row{"rings", g, run, {}};
                for (std::size_t i = 0; i < ring_of.size(); ++i) {
                    if (ring_of[i] == g) row.view_subset.push_back(i);
                }
                rows.push_back(std::move(row));
                progress(rows.back());
            }
        }
    }

    // Tables.
    const std::vector<std::string> csv_header = {
        "protocol",   "group",          "method",
        "falloff",    "radius_setting", "radius_m",
        "rounding",   "inputs",         "views",
        "setup_s",    "s_per_view",     "cpu_s_per_view",
        "psnr_valid", "psnr_valid_std", "psnr",
        "hole_pct",   "ssim",           "depth_rel_median_pct"};
    std::vector<std::vector<std::string>> csv_rows;
    json json_rows = json::array();
    for (const MatrixRow& r : rows) {
        const Setting& s = r.run.setting;
        const MeanStd pv = r.figure(&Quality::psnr_valid);
        csv_rows.push_back(
            {r.protocol, r.group, s.method, falloffName(s.falloff), s.radiusText(),
             fixed(r.run.radius.radius, 4), s.isRay() ? "-" : roundingName(s.rounding),
             s.inputs ? std::to_string(s.inputs) : "all", std::to_string(r.views().size()),
             fixed(r.setupSeconds(), 3), fixed(r.secondsPerView(), 4),
             fixed(r.cpuSecondsPerView(), 4), fixed(pv.mean, 3), fixed(pv.std, 3),
             fixed(r.figure(&Quality::psnr).mean, 3),
             fixed(100 * r.figure(&Quality::hole_fraction).mean, 3),
             fixed(r.figure(&Quality::ssim).mean, 4),
             fixed(100 * r.figure(&Quality::depth_rel_median).mean, 4)});
        json j = toJson(r.run);
        j["protocol"] = r.protocol;
        j["group"] = r.group;
        if (!r.view_subset.empty()) {
            json names = json::array();
            for (const ViewRun* v : r.views()) names.push_back(v->name);
            j["group_views"] = names;
            j["group_psnr_valid"] = {{"mean", pv.mean}, {"std", pv.std}, {"count", pv.count}};
        }
        json_rows.push_back(std::move(j));
    }

    std::vector<const MatrixRow*> centre_rows;
    for (const MatrixRow& r : rows) {
        if (r.protocol == "centre") centre_rows.push_back(&r);
    }
    std::string md = "# Speed versus error: " + data.label + "\n\n";
    md += "Machine: " + machineLine(machine) + "  \nLight field: `" + data.description + "` (" +
          std::to_string(inputs.size()) + " inputs, " + data.input_resolution +
          "), median camera spacing " + fixed(medianNeighbourSpacing(inputs), 4) +
          " m  \nCommand: `" + command + "`  \nTimes: one render per view" +
          (a.repeats > 1 ? " (fastest of " + std::to_string(a.repeats) + ")" : "") +
          "; s/view = wall-clock seconds, CPU s/view = CPU seconds of every thread (steadier "
          "on a shared machine; the plots and the ranking use it); setup = radius choice + "
          "renderer set-up and scene builds (loading excluded, shared). "
          "Radii: auto (DESIGN.md), metres, or Nx = N × the median camera spacing. psnr_valid "
          "excludes holes (the dissertation's maximum PSNR).\n\n";

    md += "## Fall-off × radius at the rig centre (Table 6.1 protocol)\n\nViews: ";
    for (std::size_t k = 0; k < centre_views.size(); ++k) {
        md += (k ? ", " : "") + centre_views[k].name;
    }
    md += centre_note.empty() ? "\n\n" : " (" + centre_note + ")\n\n";
    std::vector<std::vector<std::string>> t61;
    for (const MatrixRow* r : centre_rows) {
        const Setting& s = r->run.setting;
        t61.push_back({s.method, falloffName(s.falloff), s.radiusText(),
                       fixed(r->run.radius.radius, 4), s.isRay() ? "-" : roundingName(s.rounding),
                       fixed(r->setupSeconds(), 2), fixed(r->secondsPerView(), 3),
                       fixed(r->cpuSecondsPerView(), 3),
                       fixed(r->figure(&Quality::psnr_valid).mean, 2),
                       fixed(r->figure(&Quality::psnr).mean, 2),
                       fixed(100 * r->figure(&Quality::hole_fraction).mean, 2),
                       fixed(r->figure(&Quality::ssim).mean, 4)});
    }
    md += markdownTable({"method", "fall-off", "radius", "radius m", "rounding", "setup s",
                         "s/view", "CPU s/view", "psnr_valid", "psnr", "holes %", "ssim"},
                        t61);

    // The best speed for error: among settings with few holes, the fastest within the tolerance
    // of the best psnr_valid.
    std::vector<const MatrixRow*> eligible;
    for (const MatrixRow* r : centre_rows) {
        if (r->figure(&Quality::hole_fraction).mean <= a.max_holes) eligible.push_back(r);
    }
    const std::vector<const MatrixRow*> front = paretoFront(eligible);
    json best = nullptr;
    md += "\n## Best speed for error\n\n";
    if (!eligible.empty()) {
        double top = -1e9;
        for (const MatrixRow* r : eligible)
            top = std::max(top, r->figure(&Quality::psnr_valid).mean);
        const MatrixRow* choice = nullptr;
        for (const MatrixRow* r : front) {
            if (r->figure(&Quality::psnr_valid).mean >= top - a.tolerance_db) {
                choice = r;
                break;
            }
        }
        std::vector<std::vector<std::string>> front_rows;
        for (const MatrixRow* r : front) {
            front_rows.push_back({"`" + r->run.setting.text() + "`",
                                  fixed(r->cpuSecondsPerView(), 3), fixed(r->secondsPerView(), 3),
                                  fixed(r->figure(&Quality::psnr_valid).mean, 2),
                                  fixed(100 * r->figure(&Quality::hole_fraction).mean, 2),
                                  r == choice ? "**best**" : ""});
        }
        md += "Among the centre settings with at most " + fixed(100 * a.max_holes, 1) +
              " % holes, the Pareto front of CPU seconds per view against psnr_valid (CPU time "
              "ranks settings steadily on a shared machine); the best speed for error is the "
              "fastest setting within " +
              fixed(a.tolerance_db, 2) + " dB of the best psnr_valid (" + fixed(top, 2) +
              " dB):\n\n" +
              markdownTable({"setting", "CPU s/view", "s/view", "psnr_valid", "holes %", ""},
                            front_rows);
        if (choice) {
            md += "\nBest speed for error: **`" + choice->run.setting.text() + "`** — " +
                  fixed(choice->secondsPerView(), 3) + " s per view (" +
                  fixed(choice->cpuSecondsPerView(), 3) + " CPU s), psnr_valid " +
                  fixed(choice->figure(&Quality::psnr_valid).mean, 2) + " dB, " +
                  fixed(100 * choice->figure(&Quality::hole_fraction).mean, 2) + " % holes.\n";
            best = {{"setting", choice->run.setting.text()},
                    {"s_per_view", choice->secondsPerView()},
                    {"cpu_s_per_view", choice->cpuSecondsPerView()},
                    {"psnr_valid", choice->figure(&Quality::psnr_valid).mean},
                    {"hole_fraction", choice->figure(&Quality::hole_fraction).mean}};
        }
    } else {
        md += "No centre setting has at most " + fixed(100 * a.max_holes, 1) + " % holes.\n";
    }

    // The four directions at the centre with the default settings.
    md += "\n## Directions at the rig centre (Table 6.3 protocol), default settings\n\n";
    const MatrixRow *ray_default = nullptr, *warp_default = nullptr;
    for (const MatrixRow* r : centre_rows) {
        const std::string t = r->run.setting.text();
        if (t == "ray:gaussian:auto") ray_default = r;
        if (t == "warp:gaussian:auto:hybrid") warp_default = r;
    }
    if (ray_default && warp_default) {
        std::vector<std::vector<std::string>> t63;
        for (std::size_t k = 0; k < centre_views.size(); ++k) {
            const ViewRun &rv = ray_default->run.views[k], &wv = warp_default->run.views[k];
            if (!rv.quality || !wv.quality) continue;
            t63.push_back({rv.name, fixed(rv.quality->psnr_valid, 2),
                           fixed(100 * rv.quality->hole_fraction, 2), fixed(rv.seconds, 3),
                           fixed(wv.quality->psnr_valid, 2),
                           fixed(100 * wv.quality->hole_fraction, 2), fixed(wv.seconds, 3),
                           fixed(rv.quality->psnr_valid - wv.quality->psnr_valid, 2)});
        }
        md += markdownTable({"view", "ray psnr_valid", "ray holes %", "ray s", "warp psnr_valid",
                             "warp holes %", "warp s", "Δ psnr_valid dB"},
                            t63);
    }

    md +=
        "\n## Number of input cameras per view (every ground-truth view)\n\nPer view, the N "
        "inputs whose axes lie closest to the view's; auto radius per view for subsets (the "
        "radius column is then the mean); setup is the total over the views.\n\n";
    std::vector<std::vector<std::string>> tin;
    for (const MatrixRow& r : rows) {
        if (r.protocol != "inputs") continue;
        tin.push_back({r.run.setting.method, r.group, fixed(r.run.radius.radius, 4),
                       fixed(r.setupSeconds(), 2), fixed(r.secondsPerView(), 3),
                       fixed(r.cpuSecondsPerView(), 3),
                       fixed(r.figure(&Quality::psnr_valid).mean, 2),
                       fixed(r.figure(&Quality::psnr).mean, 2),
                       fixed(100 * r.figure(&Quality::hole_fraction).mean, 2)});
    }
    md += markdownTable({"method", "inputs", "radius m", "setup s", "s/view", "CPU s/view",
                         "psnr_valid", "psnr", "holes %"},
                        tin);

    md += "\n## Views on rings inside the rig (§6.2 protocol)\n\n";
    if (!rings_note.empty()) {
        md += "Skipped: " + rings_note + "\n";
    } else {
        md += rings_description +
              ": the rig centre and 11 positions on each ring (10, 20, 30 cm) over a quarter "
              "sphere, one fixed rotation; auto radius over all the positions. psnr_valid as mean "
              "± sample standard deviation.\n\n";
        std::vector<std::vector<std::string>> trings;
        for (const MatrixRow& r : rows) {
            if (r.protocol != "rings") continue;
            const MeanStd pv = r.figure(&Quality::psnr_valid);
            trings.push_back({r.run.setting.method, r.group, std::to_string(pv.count),
                              fixed(r.run.radius.radius, 4),
                              fixed(pv.mean, 2) + " ± " + fixed(pv.std, 2),
                              fixed(100 * r.figure(&Quality::hole_fraction).mean, 2),
                              fixed(r.secondsPerView(), 3)});
        }
        md += markdownTable(
            {"method", "positions", "views", "radius m", "psnr_valid", "holes %", "s/view"},
            trings);
    }
    md += "\nPlots: `speed_vs_error.svg` (the centre settings; pale markers have more than " +
          fixed(100 * a.max_holes, 1) +
          " % holes), `speed_vs_error_inputs.svg` (number of inputs).\n";

    // Plots.
    std::vector<PlotSeries> series;
    for (const char* method : {"ray", "warp"}) {
        for (Falloff f : {Falloff::Gaussian, Falloff::Linear}) {
            PlotSeries s;
            s.name = std::string(method) + ", " + falloffName(f);
            s.colour = std::string(method) == "ray"
                           ? (f == Falloff::Gaussian ? "#1f77b4" : "#9ecae1")
                           : (f == Falloff::Gaussian ? "#d62728" : "#fdae6b");
            s.square = f == Falloff::Linear;
            for (const MatrixRow* r : centre_rows) {
                if (r->run.setting.method != method || r->run.setting.falloff != f) continue;
                const double holes = r->figure(&Quality::hole_fraction).mean;
                s.points.push_back(
                    {r->cpuSecondsPerView(), r->figure(&Quality::psnr_valid).mean,
                     r->run.setting.text() + ", holes " + fixed(100 * holes, 2) + " %",
                     !(holes <= a.max_holes)});
            }
            series.push_back(std::move(s));
        }
    }
    std::vector<PlotPoint> front_points;
    for (const MatrixRow* r : front) {
        front_points.push_back(
            {r->cpuSecondsPerView(), r->figure(&Quality::psnr_valid).mean, "", false});
    }
    const fs::path out(a.out);
    writeText(out / "speed_vs_error.svg",
              scatterSvg("Speed versus error at the rig centre: " + data.label,
                         "CPU seconds per view, all threads (log scale)",
                         "psnr_valid (dB, holes excluded)", series, front_points, true));
    std::vector<PlotSeries> input_series;
    for (const char* method : {"ray", "warp"}) {
        PlotSeries s;
        s.name = std::string(method) + ", gaussian auto";
        s.colour = std::string(method) == "ray" ? "#1f77b4" : "#d62728";
        for (const MatrixRow& r : rows) {
            if (r.protocol != "inputs" || r.run.setting.method != method) continue;
            s.points.push_back({r.cpuSecondsPerView(), r.figure(&Quality::psnr_valid).mean,
                                r.group + " inputs", false});
        }
        input_series.push_back(std::move(s));
    }
    writeText(out / "speed_vs_error_inputs.svg",
              scatterSvg("Number of inputs per view (4, 8, 16, all): " + data.label,
                         "CPU seconds per view, all threads (log scale)",
                         "psnr_valid (dB, holes excluded)", input_series, {}, true));

    writeText(out / "speed_vs_error.md", md);
    writeText(out / "speed_vs_error.csv", csvTable(csv_header, csv_rows));
    writeText(
        out / "speed_vs_error.json",
        json({{"machine", toJson(machine)},
              {"command", command},
              {"light_field", data.description},
              {"best_speed_for_error", best},
              {"rings", rings_description.empty() ? json(rings_note) : json(rings_description)},
              {"rows", json_rows}})
                .dump(1) +
            "\n");
    std::cout << "\n"
              << md << "\nwritten: " << (out / "speed_vs_error").string() << ".{md,csv,json,svg}\n";
    return 0;
}

}  // namespace
}  // namespace odibr::bench

int main(int argc, char** argv) {
    using namespace odibr::bench;
    CLI::App app{"odibr_render_bench: time beside error for odibr's renderers"};
    app.require_subcommand(1);
    int threads = 0;
    app.add_option("--threads", threads, "Worker threads (0 = all cores)")->capture_default_str();

    TableArgs table;
    auto* table_cmd = app.add_subcommand(
        "table", "Per setting: setup, s/view, trace-only, Mrays/s, RSS, psnr against gt");
    table.source.addTo(*table_cmd);
    table_cmd->add_option("--settings", table.settings, "Settings, comma-separated")
        ->capture_default_str();
    table_cmd->add_option("--repeats", table.repeats, "Timing repeats per view")
        ->capture_default_str();
    table_cmd->add_option("--max-memory", table.max_memory, "Scene budget, e.g. 4G");
    table_cmd->add_option("--out", table.out, "Output folder")->capture_default_str();

    ScaleArgs scale;
    auto* scale_cmd = app.add_subcommand(
        "scale", "The table on synthetic 42 x 512² and 162 x 1024² rigs, with a memory budget");
    scale_cmd->add_option("--scene", scale.scene, "Synthetic scene")->capture_default_str();
    scale_cmd->add_option("--samples", scale.samples, "Colour samples per pixel and axis")
        ->capture_default_str();
    scale_cmd->add_option("--repeats", scale.repeats, "Timing repeats per view")
        ->capture_default_str();
    scale_cmd
        ->add_option("--large-repeats", scale.large_repeats,
                     "Timing repeats per view of the 162-camera rig")
        ->capture_default_str();
    scale_cmd->add_option("--views", scale.views, "42-camera rig views: centre | front")
        ->capture_default_str();
    scale_cmd->add_option("--large-views", scale.large_views, "162-camera rig views")
        ->capture_default_str();
    scale_cmd->add_option("--settings", scale.small_settings, "42-camera rig settings")
        ->capture_default_str();
    scale_cmd->add_option("--large-settings", scale.large_settings, "162-camera rig settings")
        ->capture_default_str();
    scale_cmd->add_option("--large-max-memory", scale.large_max_memory,
                          "Scene budget of the 162-camera rig, e.g. 3G (default: the renderer's)");
    scale_cmd->add_flag("--skip-large", scale.skip_large, "Only the 42-camera rig");
    scale_cmd->add_option("--out", scale.out, "Output folder")->capture_default_str();

    MatrixArgs matrix;
    auto* matrix_cmd = app.add_subcommand(
        "matrix", "Speed versus error: methods x fall-off x radius x rounding x inputs, protocols");
    matrix.source.addTo(*matrix_cmd);
    matrix_cmd->add_option("--radii", matrix.radii, "Radii: auto, metres or Nx (x spacing)")
        ->capture_default_str();
    matrix_cmd->add_option("--roundings", matrix.roundings, "Warp rounding modes")
        ->capture_default_str();
    matrix_cmd->add_option("--inputs", matrix.inputs, "Input counts per view (all is added)")
        ->capture_default_str();
    matrix_cmd
        ->add_option("--rings-scene", matrix.rings_scene,
                     "Synthetic scene of the rings protocol, or none")
        ->capture_default_str();
    matrix_cmd->add_option("--rings-rig", matrix.rings_rig, "Rig of the rings protocol")
        ->capture_default_str();
    matrix_cmd->add_option("--rings-res", matrix.rings_res, "Resolution of the rings protocol")
        ->capture_default_str();
    matrix_cmd->add_option("--rings-fov", matrix.rings_fov, "Field of view of the rings protocol")
        ->capture_default_str();
    matrix_cmd
        ->add_option("--rings-samples", matrix.rings_samples,
                     "Colour samples per pixel and axis of the rings protocol")
        ->capture_default_str();
    matrix_cmd
        ->add_option("--max-holes", matrix.max_holes,
                     "Largest hole fraction of a 'best speed for error' candidate")
        ->capture_default_str();
    matrix_cmd->add_option("--repeats", matrix.repeats, "Timing repeats per view")
        ->capture_default_str();
    matrix_cmd->add_option("--out", matrix.out, "Output folder")->capture_default_str();

    RunArgs run;
    auto* run_cmd = app.add_subcommand("run", "One setting, as the table runs it (JSON out)");
    run.source.addTo(*run_cmd);
    run.source.addSynthTo(*run_cmd);
    run_cmd->add_option("--setting", run.setting, "Setting")->capture_default_str();
    run_cmd->add_option("--repeats", run.repeats, "Timing repeats per view")->capture_default_str();
    run_cmd->add_option("--max-memory", run.max_memory, "Scene budget, e.g. 4G");
    run_cmd->add_option("--json", run.json_file, "Where to write the result")->required();
    run_cmd->add_option("--threads", threads, "Worker threads (0 = all cores)");

    CLI11_PARSE(app, argc, argv);
    std::unique_ptr<tbb::global_control> limit;
    if (threads > 0) {
        limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                      std::size_t(threads));
    }
    const std::string command = commandLine(argc, argv);
    try {
        if (table_cmd->parsed()) return runTable(table, threads, command);
        if (scale_cmd->parsed()) return runScale(scale, threads, command);
        if (matrix_cmd->parsed()) return runMatrix(matrix, command);
        if (run_cmd->parsed()) {
            const nlohmann::json result = runOne(run);
            writeText(run.json_file, result.dump(1) + "\n");
            std::printf("  %-34s %8.4f s/view  psnr_valid %s  peak RSS %.0f MiB\n",
                        run.setting.c_str(), num(result, "seconds_per_view"),
                        fixed(mean(result, "psnr_valid"), 3).c_str(),
                        num(result, "peak_rss_bytes") / kMiB);
            return 0;
        }
    } catch (const odibr::Error& e) {
        std::cerr << "odibr_render_bench: error: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "odibr_render_bench: internal error: " << e.what() << "\n";
        return 1;
    }
    return 2;
}
