#include "run_json.h"

#include <array>

#include "tables.h"

namespace odibr::bench {

namespace {

// The figures of odibr eval the bench reports.
constexpr std::array<FigureKey, 7> kReported = {{
    {"psnr", &ViewFigures::psnr},
    {"psnr_valid", &ViewFigures::psnr_valid},
    {"hole_fraction", &ViewFigures::hole_fraction},
    {"ssim", &ViewFigures::ssim},
    {"depth_rel_median", &ViewFigures::depth_rel_median},
    {"psnr_edge", &ViewFigures::psnr_edge},
    {"psnr_smooth", &ViewFigures::psnr_smooth},
}};

nlohmann::json meanStdJson(const MeanStd& m) {
    return {{"mean", jsonNumber(m.mean)}, {"std", jsonNumber(m.std)}, {"count", m.count}};
}

nlohmann::json viewJson(const ViewRun& v) {
    nlohmann::json j = {{"name", v.name},
                        {"seconds", jsonNumber(v.seconds)},
                        {"trace_seconds", jsonNumber(v.trace_seconds)},
                        {"cpu_seconds", jsonNumber(v.cpu_seconds)},
                        {"trace_cpu_seconds", jsonNumber(v.trace_cpu_seconds)},
                        {"pixels", v.pixels}};
    if (v.figures) {
        for (const FigureKey& f : kReported) j[f.key] = jsonNumber((*v.figures).*f.member);
    }
    return j;
}

// What only the ray renderer measures.
void addRayJson(nlohmann::json& j, const SettingRun& run) {
    j["trace_seconds_per_view"] = jsonNumber(run.traceSecondsPerView());
    j["edge_samples"] = run.setting.edge_samples;
    j["edge_subdivision"] = run.setting.edge_subdivision;
    j["rays"] = run.rays;
    j["exact"] = run.setting.exact;
    j["queries"] = run.queries;
    j["active_cameras_per_ray"] = run.activeCamerasPerRay();
    j["bvh_queries_per_ray"] = run.queriesPerRay();
    j["gathered_per_ray"] = run.gatheredPerRay();
    j["scene_builds"] = run.stats.scene_builds;
    j["surfels"] = run.stats.surfels;
    j["scene_bytes_peak"] = run.stats.scene_bytes_peak;
    j["scene_build_seconds"] = run.stats.build_seconds;
}

}  // namespace

nlohmann::json toJson(const SettingRun& run) {
    nlohmann::json views = nlohmann::json::array();
    for (const ViewRun& v : run.views) views.push_back(viewJson(v));
    nlohmann::json j = {{"setting", run.setting.text()},
                        {"method", run.setting.method},
                        {"falloff", falloffName(run.setting.falloff)},
                        {"radius_setting", run.setting.radiusText()},
                        {"radius", run.radius.radius},
                        {"radius_spacing", run.radius.spacing},
                        {"radius_seconds", run.radius_seconds},
                        {"build_seconds", run.build_seconds},
                        {"seconds_per_view", jsonNumber(run.secondsPerView())},
                        {"threads", run.threads},
                        {"views", views}};
    for (const FigureKey& f : kReported) j[f.key] = meanStdJson(run.figure(f.member));
    if (run.setting.isRay()) {
        addRayJson(j, run);
    } else {
        j["rounding"] = roundingName(run.setting.rounding);
    }
    if (run.setting.inputs > 0) j["inputs"] = run.setting.inputs;
    return j;
}

}  // namespace odibr::bench
