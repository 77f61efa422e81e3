#include "report.h"

#include <algorithm>
#include <cmath>
#include <iostream>

#include "tables.h"

namespace odibr::bench {

namespace fs = std::filesystem;
using nlohmann::json;

double num(const json& j, const char* key) {
    const auto it = j.find(key);
    return it == j.end() || !it->is_number() ? std::nan("") : it->get<double>();
}
double mean(const json& j, const char* key) {
    const auto it = j.find(key);
    return it == j.end() || !it->is_object() ? std::nan("") : num(*it, "mean");
}

namespace {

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

using Rows = std::vector<std::vector<std::string>>;

const std::vector<std::string> kCsvHeader = {"source",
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
                                             "bvh_queries_per_ray",
                                             "gathered_per_ray",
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

const std::vector<std::string> kMarkdownHeader = {
    "source",      "setting",      "radius m",     "load s",           "build s",
    "s/view",      "trace s/view", "render/trace", "CPU render/trace", "Mrays/s",
    "Mqueries/s",  "CPU ns/query", "CPU share",    "CPU s/view",       "cams/ray",
    "queries/ray", "gathered/ray", "B/surfel",     "scene MiB",        "peak RSS MiB",
    "psnr_valid",  "holes %",      "ssim"};

std::vector<std::string> csvRow(const json& r, const Derived& d) {
    return {r.value("label", ""),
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
            fixed(num(r, "bvh_queries_per_ray"), 3),
            fixed(num(r, "gathered_per_ray"), 3),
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
            fixed(100 * mean(r, "depth_rel_median"), 4)};
}

std::vector<std::string> markdownRow(const json& r, const Derived& d) {
    const bool ray = r.value("method", "") == "ray";
    const std::string setting = r.value("setting", "");
    return {r.value("label", ""),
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
            fixed(d.cpu_per_view, 3),
            ray ? fixed(num(r, "active_cameras_per_ray"), 2) : "-",
            ray ? fixed(num(r, "bvh_queries_per_ray"), 2) : "-",
            ray ? fixed(num(r, "gathered_per_ray"), 2) : "-",
            ray ? fixed(d.bytes_per_surfel, 1) : "-",
            ray ? fixed(num(r, "scene_bytes_peak") / kMiB, 0) : "-",
            fixed(num(r, "peak_rss_bytes") / kMiB, 0),
            fixed(mean(r, "psnr_valid"), 2),
            fixed(100 * mean(r, "hole_fraction"), 2),
            fixed(mean(r, "ssim"), 4)};
}

// Same source, fall-off, radius setting and inputs: a ray run and a warp run to compare.
bool comparable(const json& ray, const json& warp) {
    return ray.value("method", "") == "ray" && warp.value("method", "") == "warp" &&
           warp.value("label", "") == ray.value("label", "") &&
           warp.value("falloff", "") == ray.value("falloff", "") &&
           warp.value("radius_setting", "") == ray.value("radius_setting", "") &&
           warp.value("inputs", 0) == ray.value("inputs", 0);
}

struct Ratios {
    json data = json::array();
    Rows rows;
};

// Ray against warp for every comparable pair.
Ratios ratiosOf(const std::vector<json>& runs) {
    Ratios out;
    for (const json& r : runs) {
        for (const json& w : runs) {
            if (!comparable(r, w)) continue;
            const Derived dr = derive(r), dw = derive(w);
            const double time = dr.s_per_view / dw.s_per_view;
            const double setup = num(r, "setup_seconds") / num(w, "setup_seconds");
            const double psnr_valid = mean(r, "psnr_valid") - mean(w, "psnr_valid");
            const double psnr = mean(r, "psnr") - mean(w, "psnr");
            const double holes = 100 * (mean(r, "hole_fraction") - mean(w, "hole_fraction"));
            out.data.push_back({{"source", r.value("label", "")},
                                {"ray", r.value("setting", "")},
                                {"warp", w.value("setting", "")},
                                {"time_ray_over_warp", time},
                                {"setup_ray_over_warp", setup},
                                {"psnr_valid_ray_minus_warp", psnr_valid},
                                {"psnr_ray_minus_warp", psnr},
                                {"holes_pct_ray_minus_warp", holes}});
            out.rows.push_back({r.value("label", ""), "`" + r.value("setting", "") + "`",
                                "`" + w.value("setting", "") + "`", fixed(dr.render_over_trace, 2),
                                fixed(time, 2), fixed(setup, 2), fixed(psnr_valid, 2),
                                fixed(psnr, 2), fixed(holes, 2)});
        }
    }
    return out;
}

const char* const kColumnsNote =
    "\nColumns: load = reading (or synthesizing) the inputs; build = renderer set-up and "
    "surfel scene builds for every view (prepare()); s/view and trace s/view = mean over "
    "the views of the fastest of the repeats of render() and traceOnly() (the first-hit "
    "queries alone); render/trace = their ratio; Mrays/s = view pixels per second of "
    "render(); Mqueries/s = first-hit queries in the cameras' scenes per second of "
    "traceOnly(); CPU ns/query = CPU time (all threads) of traceOnly() per such query (with "
    "the hits gathered from depth maps on the default path; an `exact` setting traces every "
    "active camera), far steadier than wall time on a shared machine; "
    "CPU render/trace = the ratio in CPU time; CPU share = CPU time of render() over "
    "wall time × threads (below 1: the cores were shared or idle); CPU s/view = CPU time "
    "of render() per view, all threads; cams/ray = active cameras per primary ray, "
    "queries/ray = those traced, gathered/ray = those taken from their depth maps; B/surfel = "
    "scene bytes (surfel buffers and BVH) per surfel; "
    "peak RSS = the run's process (getrusage); psnr_valid = PSNR on 8-bit sRGB with holes "
    "excluded, mean over the views; Δ = ray − warp.\n";

}  // namespace

Report reportTable(const std::vector<json>& runs, const std::string& title,
                   const std::vector<std::string>& context) {
    Rows csv_rows, md_rows;
    for (const json& r : runs) {
        const Derived d = derive(r);
        csv_rows.push_back(csvRow(r, d));
        md_rows.push_back(markdownRow(r, d));
    }
    const Ratios ratios = ratiosOf(runs);
    Report out;
    std::string md = "# " + title + "\n\n";
    for (const std::string& line : context) md += line + "  \n";
    md += "\n" + markdownTable(kMarkdownHeader, md_rows);
    if (!ratios.rows.empty()) {
        md += "\n## Ratios (same source, fall-off, radius setting and inputs)\n\n";
        md += markdownTable({"source", "ray", "warp", "ray render/trace", "time ray/warp",
                             "setup ray/warp", "Δ psnr_valid dB", "Δ psnr dB", "Δ holes pp"},
                            ratios.rows);
    }
    md += kColumnsNote;
    out.markdown = md;
    out.csv = csvTable(kCsvHeader, csv_rows);
    out.data = {{"title", title}, {"runs", runs}, {"ratios", ratios.data}};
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

}  // namespace odibr::bench
