#include "setting_run.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "data.h"
#include "machine.h"
#include "odibr/render.h"
#include "ray/ray_renderer.h"

namespace odibr::bench {

MeanStd meanStd(const std::vector<double>& values) {
    MeanStd m;
    m.count = values.size();
    if (values.empty()) {
        m.mean = m.std = std::nan("");
        return m;
    }
    m.mean = std::accumulate(values.begin(), values.end(), 0.0) / double(values.size());
    double sq = 0;
    for (double v : values) sq += (v - m.mean) * (v - m.mean);
    m.std = values.size() > 1 ? std::sqrt(sq / double(values.size() - 1)) : 0.0;
    return m;
}

MeanStd figureOf(const std::vector<const ViewRun*>& views, double ViewFigures::*figure) {
    std::vector<double> values;
    for (const ViewRun* v : views) {
        if (v->figures && std::isfinite((*v->figures).*figure)) {
            values.push_back((*v->figures).*figure);
        }
    }
    return meanStd(values);
}

double SettingRun::secondsPerView() const {
    double sum = 0;
    for (const ViewRun& v : views) sum += v.seconds;
    return views.empty() ? std::nan("") : sum / double(views.size());
}

double SettingRun::traceSecondsPerView() const {
    if (!setting.isRay() || views.empty()) return std::nan("");
    double sum = 0;
    for (const ViewRun& v : views) sum += v.trace_seconds;
    return sum / double(views.size());
}

MeanStd SettingRun::figure(double ViewFigures::*member) const {
    std::vector<const ViewRun*> all;
    for (const ViewRun& v : views) all.push_back(&v);
    return figureOf(all, member);
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Each view's entry before the first repeat: the fastest times start at infinity.
std::vector<ViewRun> emptyViewRuns(const std::vector<Camera>& views) {
    std::vector<ViewRun> runs(views.size());
    for (std::size_t i = 0; i < views.size(); ++i) {
        runs[i].name = views[i].name;
        runs[i].pixels = std::size_t(views[i].width) * views[i].height;
        runs[i].seconds = runs[i].trace_seconds = kInf;
        runs[i].cpu_seconds = runs[i].trace_cpu_seconds = kInf;
    }
    return runs;
}

// The first-hit queries of one view alone; the first repeat counts the rays and queries.
void timeTrace(const RayRenderer& ray, const Camera& view, bool count, ViewRun& out,
               SettingRun& run) {
    const RenderStats before = ray.stats();
    const double cpu = cpuSeconds();
    Stopwatch clock;
    (void)ray.traceOnly(view);
    out.trace_seconds = std::min(out.trace_seconds, clock.seconds());
    out.trace_cpu_seconds = std::min(out.trace_cpu_seconds, cpuSeconds() - cpu);
    if (count) {
        const RenderStats after = ray.stats();
        run.rays += after.rays - before.rays;
        run.active += after.camera_rays - before.camera_rays;
        run.queries += after.bvh_queries - before.bvh_queries;
        run.gathered += after.gathered - before.gathered;
    }
}

Film timeRender(const Renderer& renderer, const Camera& view, ViewRun& out) {
    const double cpu = cpuSeconds();
    Stopwatch clock;
    Film film = renderer.render(view);
    out.seconds = std::min(out.seconds, clock.seconds());
    out.cpu_seconds = std::min(out.cpu_seconds, cpuSeconds() - cpu);
    return film;
}

// Times never taken (no trace-only pass) read as undefined.
void clearUntimed(std::vector<ViewRun>& views) {
    for (ViewRun& v : views) {
        if (!std::isfinite(v.trace_seconds)) v.trace_seconds = std::nan("");
        if (!std::isfinite(v.trace_cpu_seconds)) v.trace_cpu_seconds = std::nan("");
    }
}

// One view's run of a setting added to the total of a per-view run.
void addViewRun(SettingRun& total, const SettingRun& one) {
    total.threads = one.threads;
    total.radius = one.radius;
    total.radius_seconds += one.radius_seconds;
    total.build_seconds += one.build_seconds;
    total.views.push_back(one.views.front());
    total.rays += one.rays;
    total.active += one.active;
    total.queries += one.queries;
    total.gathered += one.gathered;
    total.stats.rays += one.stats.rays;
    total.stats.camera_rays += one.stats.camera_rays;
    total.stats.bvh_queries += one.stats.bvh_queries;
    total.stats.gathered += one.stats.gathered;
    total.stats.scene_builds += one.stats.scene_builds;
    total.stats.surfels += one.stats.surfels;
    total.stats.build_seconds += one.stats.build_seconds;
    total.stats.scene_bytes_peak =
        std::max(total.stats.scene_bytes_peak, one.stats.scene_bytes_peak);
}

}  // namespace

SettingRun runSetting(std::shared_ptr<const LightField> light_field,
                      const std::vector<Camera>& views, const std::vector<const View*>& truths,
                      const Setting& setting, const RunOptions& options) {
    SettingRun run;
    run.setting = setting;
    run.threads = machineInfo().threads;
    Stopwatch radius_clock;
    run.radius = resolveRadius(setting, light_field->cameras(), views);
    run.radius_seconds = radius_clock.seconds();

    Stopwatch build_clock;
    const std::unique_ptr<Renderer> renderer =
        makeRenderer(std::move(light_field),
                     renderOptionsOf(setting, run.radius.radius, options.max_memory_bytes), views);
    renderer->prepare(views);
    run.build_seconds = build_clock.seconds();
    // The trace-only pass is the ray renderer's own.
    const auto* ray = dynamic_cast<const RayRenderer*>(renderer.get());

    run.views = emptyViewRuns(views);
    const int repeats = std::max(1, options.repeats);
    for (int rep = 0; rep < repeats; ++rep) {
        for (std::size_t i = 0; i < views.size(); ++i) {
            if (ray && options.trace) timeTrace(*ray, views[i], rep == 0, run.views[i], run);
            const Film film = timeRender(*renderer, views[i], run.views[i]);
            if (rep == repeats - 1 && i < truths.size() && truths[i]) {
                run.views[i].figures = evaluateFilm(film, *truths[i]);
            }
        }
    }
    clearUntimed(run.views);
    if (ray) run.stats = ray->stats();
    return run;
}

SettingRun runSettingPerView(const LightField& light_field, const std::vector<Camera>& views,
                             const std::vector<const View*>& truths, const Setting& setting,
                             const RunOptions& options) {
    SettingRun total;
    total.setting = setting;
    double radius_sum = 0;
    for (std::size_t i = 0; i < views.size(); ++i) {
        auto subset = std::make_shared<const LightField>(
            nearestInputs(light_field, views[i], setting.inputs));
        const SettingRun one =
            runSetting(std::move(subset), {views[i]}, {i < truths.size() ? truths[i] : nullptr},
                       setting, options);
        radius_sum += one.radius.radius;
        addViewRun(total, one);
    }
    if (!views.empty()) total.radius.radius = radius_sum / double(views.size());
    return total;
}

}  // namespace odibr::bench
