#pragma once
// What the benchmark programs share: where the data is, the machine they ran on, light fields
// synthesized in memory, render settings by name, timing of one setting over a set of views,
// the figures of a rendered view against its ground truth, and small table and plot writers.

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "odibr/disk_window.h"
#include "odibr/film.h"
#include "odibr/lightfield.h"
#include "odibr/synth.h"
#include "ray/ray_renderer.h"
#include "warp/forward_warper.h"

namespace odibr::bench {

// --- Data --------------------------------------------------------------------------------------

// The light field named by the environment variable `env` when it is set, else the first of
// `candidates` that holds a cameras.json; relative paths are tried from the working directory
// and then from the source tree. Throws odibr::Error when none exists.
[[nodiscard]] std::filesystem::path findLightField(const char* env,
                                                   const std::vector<std::string>& candidates);
// DIR/gt when it holds a cameras.json; nothing otherwise.
[[nodiscard]] std::optional<std::filesystem::path> gtFolderOf(const std::filesystem::path& dir);

// A light field rendered in memory by the synthetic truth source. Colour goes through 8-bit
// sRGB as in a light field written to disk; depth stays exact float.
[[nodiscard]] LightField synthesizeLightField(const SynthScene& scene,
                                              const std::vector<Camera>& cameras, int samples,
                                              const std::string& content_name);
// Bytes of colour and depth pixels a light field holds.
[[nodiscard]] std::size_t lightFieldBytes(const LightField& light_field);
// The `count` inputs whose viewing axes lie closest to the view's (ties: nearest centre), as a
// light field of copies; all of them when count is 0 or not smaller than the rig.
[[nodiscard]] LightField nearestInputs(const LightField& light_field, const Camera& view,
                                       std::size_t count);
// Views of a set whose centre lies within 1 mm of the rig centre.
[[nodiscard]] std::vector<std::size_t> centreViewIndices(const std::vector<Camera>& views,
                                                         const Vec3d& rig_centre);

// --- Machine -----------------------------------------------------------------------------------

struct MachineInfo {
    std::string cpu;
    int logical_cores = 0;
    int threads = 0;  // worker threads the renderers may use
    std::size_t memory_bytes = 0;
    std::string compiler;
    std::string build;  // "release" (NDEBUG) or "debug"
    std::string date_utc;
};
[[nodiscard]] MachineInfo machineInfo();
[[nodiscard]] nlohmann::json toJson(const MachineInfo& machine);
[[nodiscard]] std::string machineLine(const MachineInfo& machine);

// Peak resident set size of this process so far (getrusage).
[[nodiscard]] std::size_t peakRssBytes();
// CPU seconds (user and system, every thread) this process has used so far; on a shared
// machine CPU time per unit of work varies far less than wall-clock time.
[[nodiscard]] double cpuSeconds();

class Stopwatch {
  public:
    Stopwatch() : m_start(std::chrono::steady_clock::now()) {}
    [[nodiscard]] double seconds() const {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
    }

  private:
    std::chrono::steady_clock::time_point m_start;
};

// --- Settings ----------------------------------------------------------------------------------

// One renderer configuration. Text form: METHOD[:FALLOFF[:RADIUS[:OPTION]...]] with METHOD ray
// or warp, FALLOFF gaussian or linear, RADIUS auto, metres ("0.15") or a multiple of the rig's
// median camera spacing ("0.75x"), and OPTIONs nearest | four | hybrid (warp rounding),
// edge=N (ray: N × N colour rays on depth edges) and inputs=N (per view, the N inputs that look
// most nearly its way). Defaults: gaussian, auto, hybrid, edge=3, all inputs.
struct Setting {
    std::string method = "ray";
    Falloff falloff = Falloff::Gaussian;
    double radius_metres = 0;  // 0 with radius_factor 0: auto
    double radius_factor = 0;  // × median spacing
    Rounding rounding = Rounding::Hybrid;
    int edge_samples = 3;
    std::size_t inputs = 0;  // 0 = all

    [[nodiscard]] bool isRay() const { return method == "ray"; }
    [[nodiscard]] bool autoRadius() const { return radius_metres == 0 && radius_factor == 0; }
    [[nodiscard]] std::string radiusText() const;
    [[nodiscard]] std::string text() const;  // parses back to the same setting
};
[[nodiscard]] Setting parseSetting(const std::string& text);
[[nodiscard]] std::vector<std::string> splitList(const std::string& text, char separator = ',');

// The radius a setting uses for these views of these inputs.
[[nodiscard]] RadiusChoice resolveRadius(const Setting& setting, const std::vector<Camera>& inputs,
                                         const std::vector<Camera>& views);

// --- Figures -----------------------------------------------------------------------------------

// The figures of odibr eval, computed in memory from a film and its ground-truth view.
struct Quality {
    double psnr = 0, psnr_valid = 0, hole_fraction = 0, ssim = 0;
    double depth_rel_median = 0;  // NaN when the truth has no valid depth
};
[[nodiscard]] Quality measure(const Film& film, const View& truth);

struct MeanStd {
    double mean = 0, std = 0;  // sample standard deviation (0 for one value)
    std::size_t count = 0;
};
[[nodiscard]] MeanStd meanStd(const std::vector<double>& values);

// --- Running one setting -----------------------------------------------------------------------

struct ViewRun {
    std::string name;
    double seconds = 0;        // render(), fastest of the repeats
    double trace_seconds = 0;  // traceOnly() (ray), fastest of the repeats
    double cpu_seconds = 0;    // CPU time of render(), least of the repeats
    double trace_cpu_seconds = 0;
    std::size_t pixels = 0;
    std::optional<Quality> quality;  // against the view's truth, when it has one
};

struct SettingRun {
    Setting setting;
    RadiusChoice radius;
    double radius_seconds = 0;  // choosing the radius
    double build_seconds = 0;   // renderer construction and scene builds (ray: prepare())
    std::vector<ViewRun> views;
    // Ray only, from the trace-only passes over every view: primary rays and first-hit queries.
    std::size_t rays = 0, queries = 0;
    RenderStats stats;
    int threads = 0;

    [[nodiscard]] double secondsPerView() const;
    [[nodiscard]] double traceSecondsPerView() const;
    [[nodiscard]] double activeCamerasPerRay() const { return rays ? double(queries) / rays : 0; }
    [[nodiscard]] MeanStd figure(double Quality::*member) const;
};

struct RunOptions {
    int repeats = 3;    // timing repeats per view (the fastest counts)
    bool trace = true;  // also time traceOnly() for the ray renderer
    std::size_t max_memory_bytes = 0;
};

// Renders every view with one setting (each repeat renders all views once, in order) and
// measures each film against truths[i] when it is not null.
[[nodiscard]] SettingRun runSetting(const LightField& light_field, const std::vector<Camera>& views,
                                    const std::vector<const View*>& truths, const Setting& setting,
                                    const RunOptions& options);
// The same with the setting's own per-view input selection (inputs=N): one renderer per view,
// whose setup goes into build_seconds.
[[nodiscard]] SettingRun runSettingPerView(const LightField& light_field,
                                           const std::vector<Camera>& views,
                                           const std::vector<const View*>& truths,
                                           const Setting& setting, const RunOptions& options);
[[nodiscard]] nlohmann::json toJson(const SettingRun& run);

// --- Output ------------------------------------------------------------------------------------

// A number as table text: fixed precision, "-" for NaN.
[[nodiscard]] std::string fixed(double value, int precision);
// Markdown table from a header and rows of cells.
[[nodiscard]] std::string markdownTable(const std::vector<std::string>& header,
                                        const std::vector<std::vector<std::string>>& rows);
// CSV from the same (cells with commas or quotes are quoted).
[[nodiscard]] std::string csvTable(const std::vector<std::string>& header,
                                   const std::vector<std::vector<std::string>>& rows);
void writeText(const std::filesystem::path& file, const std::string& text);

struct PlotPoint {
    double x, y;
    std::string label;   // shown on hover
    bool faded = false;  // drawn pale (e.g. a setting outside a constraint)
};
struct PlotSeries {
    std::string name;
    std::string colour;   // SVG colour
    bool square = false;  // marker: square, else circle
    std::vector<PlotPoint> points;
};
// A scatter plot as SVG: logarithmic x axis when log_x, linear y axis; `front` (may be empty)
// is drawn as a line through its points in x order.
[[nodiscard]] std::string scatterSvg(const std::string& title, const std::string& x_label,
                                     const std::string& y_label,
                                     const std::vector<PlotSeries>& series,
                                     const std::vector<PlotPoint>& front, bool log_x);

}  // namespace odibr::bench
