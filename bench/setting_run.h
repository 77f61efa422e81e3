#pragma once
// Timing one setting over a set of views through the render pipeline, each film measured
// against its ground truth with the figures of odibr eval.

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "odibr/evaluate.h"
#include "odibr/lightfield.h"
#include "odibr/renderer.h"
#include "setting.h"

namespace odibr::bench {

struct MeanStd {
    double mean = 0, std = 0;  // sample standard deviation (0 for one value)
    std::size_t count = 0;
};
[[nodiscard]] MeanStd meanStd(const std::vector<double>& values);

struct ViewRun {
    std::string name;
    double seconds = 0;        // render(), fastest of the repeats
    double trace_seconds = 0;  // traceOnly() (ray), fastest of the repeats
    double cpu_seconds = 0;    // CPU time of render(), least of the repeats
    double trace_cpu_seconds = 0;
    std::size_t pixels = 0;
    std::optional<ViewFigures> figures;  // against the view's truth, when it has one
};

// The defined values of one figure over some views, as mean and spread.
[[nodiscard]] MeanStd figureOf(const std::vector<const ViewRun*>& views,
                               double ViewFigures::*figure);

struct SettingRun {
    Setting setting;
    RadiusChoice radius;
    double radius_seconds = 0;  // choosing the radius
    double build_seconds = 0;   // renderer construction and scene builds (ray: prepare())
    std::vector<ViewRun> views;
    // Ray only, from the trace-only passes over every view: primary rays, their active cameras,
    // first-hit queries and hits gathered from depth maps.
    std::size_t rays = 0, active = 0, queries = 0, gathered = 0;
    RenderStats stats;
    int threads = 0;

    [[nodiscard]] double secondsPerView() const;
    [[nodiscard]] double traceSecondsPerView() const;
    [[nodiscard]] double activeCamerasPerRay() const { return perRay(active); }
    [[nodiscard]] double queriesPerRay() const { return perRay(queries); }
    [[nodiscard]] double gatheredPerRay() const { return perRay(gathered); }
    [[nodiscard]] double perRay(std::size_t n) const { return rays ? double(n) / rays : 0; }
    [[nodiscard]] MeanStd figure(double ViewFigures::*member) const;
};

struct RunOptions {
    int repeats = 3;    // timing repeats per view (the fastest counts)
    bool trace = true;  // also time traceOnly() for the ray renderer
    std::size_t max_memory_bytes = 0;
};

// Renders every view with one setting (each repeat renders all views once, in order) and
// measures each film against truths[i] when it is not null.
[[nodiscard]] SettingRun runSetting(std::shared_ptr<const LightField> light_field,
                                    const std::vector<Camera>& views,
                                    const std::vector<const View*>& truths, const Setting& setting,
                                    const RunOptions& options);
// The same with the setting's own per-view input selection (inputs=N): one renderer per view,
// whose setup goes into build_seconds.
[[nodiscard]] SettingRun runSettingPerView(const LightField& light_field,
                                           const std::vector<Camera>& views,
                                           const std::vector<const View*>& truths,
                                           const Setting& setting, const RunOptions& options);

}  // namespace odibr::bench
