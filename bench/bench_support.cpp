#include "bench_support.h"

#include <sys/resource.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <limits>
#include <memory>
#include <numeric>
#include <sstream>
#include <thread>

#include "odibr/error.h"
#include "odibr/image_io.h"
#include "odibr/metrics.h"
#include "options.h"

#ifndef ODIBR_SOURCE_DIR
#define ODIBR_SOURCE_DIR "."
#endif

namespace odibr::bench {

namespace fs = std::filesystem;
using cli::parseFalloff;
using cli::parseMemorySize;
using cli::parseRounding;

// --- Data --------------------------------------------------------------------------------------

namespace {

bool holdsLightField(const fs::path& dir) {
    std::error_code ec;
    return fs::is_regular_file(dir / "cameras.json", ec) ||
           (dir.extension() == ".json" && fs::is_regular_file(dir, ec));
}

}  // namespace

fs::path findLightField(const char* env, const std::vector<std::string>& candidates) {
    if (const char* named = env ? std::getenv(env) : nullptr; named && *named) {
        if (!holdsLightField(named)) {
            throw Error(named, env, named, "no cameras.json there");
        }
        return named;
    }
    for (const std::string& candidate : candidates) {
        const fs::path path(candidate);
        if (holdsLightField(path)) return path;
        if (path.is_relative() && holdsLightField(fs::path(ODIBR_SOURCE_DIR) / path)) {
            return (fs::path(ODIBR_SOURCE_DIR) / path).lexically_normal();
        }
    }
    std::string tried;
    for (const std::string& c : candidates) tried += (tried.empty() ? "" : ", ") + c;
    throw Error("", "light field", tried, "none of these holds a cameras.json");
}

std::optional<fs::path> gtFolderOf(const fs::path& dir) {
    const fs::path base = dir.extension() == ".json" ? dir.parent_path() : dir;
    if (holdsLightField(base / "gt")) return base / "gt";
    return std::nullopt;
}

LightField synthesizeLightField(const SynthScene& scene, const std::vector<Camera>& cameras,
                                int samples, const std::string& content_name) {
    LightField lf;
    lf.content_name = content_name;
    double near = std::numeric_limits<double>::infinity(), far = 0;
    for (const Camera& camera : cameras) {
        View view;
        view.entry.camera = camera;
        Image color;
        renderView(scene, camera, samples, color, view.depth);
        // Through 8-bit sRGB codes, as a light field on disk stores colour.
        Image encoded = srgbEncoded(color);
        for (float& v : encoded.pixels) v = float(quantize8(v)) / 255.0f;
        view.color = srgbDecoded(encoded);
        for (float z : view.depth.pixels) {
            if (z > 0) {
                near = std::min(near, double(z));
                far = std::max(far, double(z));
            } else {
                ++view.invalid_depth;
            }
        }
        view.entry.has_invalid_depth = view.invalid_depth > 0;
        view.entry.depth_is_distance = camera.projection == Projection::Equirectangular;
        lf.views.push_back(std::move(view));
    }
    if (!(near < far)) far = near * (1 + 1e-6);
    for (View& view : lf.views) {
        view.entry.camera.depth_near = near;
        view.entry.camera.depth_far = far;
    }
    return lf;
}

std::size_t lightFieldBytes(const LightField& light_field) {
    std::size_t bytes = 0;
    for (const View& v : light_field.views) {
        bytes += (v.color.pixels.size() + v.depth.pixels.size()) * sizeof(float);
    }
    return bytes;
}

LightField nearestInputs(const LightField& light_field, const Camera& view, std::size_t count) {
    const std::size_t n = light_field.views.size();
    LightField subset;
    subset.dir = light_field.dir;
    subset.content_name = light_field.content_name;
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    if (count > 0 && count < n) {
        const Vec3d axis = view.axis();
        std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
            const Camera &ca = light_field.views[a].camera(), &cb = light_field.views[b].camera();
            const double da = ca.axis().dot(axis), db = cb.axis().dot(axis);
            if (da != db) return da > db;
            return (ca.C - view.C).norm() < (cb.C - view.C).norm();
        });
        order.resize(count);
        std::sort(order.begin(), order.end());
    }
    for (std::size_t i : order) subset.views.push_back(light_field.views[i]);
    return subset;
}

std::vector<std::size_t> centreViewIndices(const std::vector<Camera>& views,
                                           const Vec3d& rig_centre) {
    std::vector<std::size_t> indices;
    for (std::size_t i = 0; i < views.size(); ++i) {
        if ((views[i].C - rig_centre).norm() < 1e-3) indices.push_back(i);
    }
    return indices;
}

// --- Machine -----------------------------------------------------------------------------------

MachineInfo machineInfo() {
    MachineInfo m;
    std::ifstream cpuinfo("/proc/cpuinfo");
    for (std::string line; std::getline(cpuinfo, line);) {
        if (line.rfind("model name", 0) == 0) {
            const auto colon = line.find(':');
            m.cpu = colon == std::string::npos ? line : line.substr(colon + 2);
            break;
        }
    }
    m.logical_cores = int(std::thread::hardware_concurrency());
    m.threads = int(std::min<std::size_t>(
        std::size_t(tbb::this_task_arena::max_concurrency()),
        tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
    const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
    m.memory_bytes = pages > 0 && page > 0 ? std::size_t(pages) * std::size_t(page) : 0;
#if defined(__clang__)
    m.compiler = "clang " __clang_version__;
#elif defined(__GNUC__)
    m.compiler = "gcc " __VERSION__;
#else
    m.compiler = "unknown";
#endif
#ifdef NDEBUG
    m.build = "release";
#else
    m.build = "debug";
#endif
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    char date[32];
    std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", &utc);
    m.date_utc = date;
    return m;
}

nlohmann::json toJson(const MachineInfo& m) {
    return {{"cpu", m.cpu},           {"logical_cores", m.logical_cores},
            {"threads", m.threads},   {"memory_bytes", m.memory_bytes},
            {"compiler", m.compiler}, {"build", m.build},
            {"date_utc", m.date_utc}};
}

std::string machineLine(const MachineInfo& m) {
    char text[512];
    std::snprintf(text, sizeof text, "%s, %d logical cores (%d threads used), %.1f GiB RAM, %s, %s",
                  m.cpu.c_str(), m.logical_cores, m.threads, double(m.memory_bytes) / (1 << 30),
                  m.compiler.c_str(), m.date_utc.c_str());
    return text;
}

std::size_t peakRssBytes() {
    rusage usage{};
    if (::getrusage(RUSAGE_SELF, &usage) != 0) return 0;
    return std::size_t(usage.ru_maxrss) * 1024;  // kilobytes on Linux
}

double cpuSeconds() {
    rusage usage{};
    if (::getrusage(RUSAGE_SELF, &usage) != 0) return 0;
    const auto seconds = [](const timeval& t) { return double(t.tv_sec) + 1e-6 * t.tv_usec; };
    return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

// --- Settings ----------------------------------------------------------------------------------

std::vector<std::string> splitList(const std::string& text, char separator) {
    std::vector<std::string> items;
    std::stringstream in(text);
    for (std::string item; std::getline(in, item, separator);) {
        if (!item.empty()) items.push_back(item);
    }
    return items;
}

namespace {

double parsePositive(const std::string& text, const std::string& field, const std::string& whole) {
    std::size_t used = 0;
    double value = 0;
    try {
        value = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != text.size() || !std::isfinite(value) || !(value > 0)) {
        throw Error("", field, whole, "'" + text + "' is not a positive number");
    }
    return value;
}

std::string shortNumber(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
}

}  // namespace

std::string Setting::radiusText() const {
    if (radius_factor > 0) return shortNumber(radius_factor) + "x";
    if (radius_metres > 0) return shortNumber(radius_metres);
    return "auto";
}

std::string Setting::text() const {
    std::string t = method + ":" + falloffName(falloff) + ":" + radiusText();
    if (isRay()) {
        if (edge_samples != 3) t += ":edge=" + std::to_string(edge_samples);
    } else {
        t += std::string(":") + roundingName(rounding);
    }
    if (inputs > 0) t += ":inputs=" + std::to_string(inputs);
    return t;
}

Setting parseSetting(const std::string& text) {
    const std::vector<std::string> parts = splitList(text, ':');
    if (parts.empty() || (parts[0] != "ray" && parts[0] != "warp")) {
        throw Error("", "setting", text, "expected ray or warp first");
    }
    Setting s;
    s.method = parts[0];
    if (parts.size() > 1) s.falloff = parseFalloff(parts[1]);
    if (parts.size() > 2 && parts[2] != "auto") {
        const std::string& r = parts[2];
        if (!r.empty() && r.back() == 'x') {
            s.radius_factor = parsePositive(r.substr(0, r.size() - 1), "setting radius", text);
        } else {
            s.radius_metres = parsePositive(r, "setting radius", text);
        }
    }
    for (std::size_t k = 3; k < parts.size(); ++k) {
        const std::string& o = parts[k];
        if (o == "nearest" || o == "four" || o == "hybrid") {
            s.rounding = parseRounding(o);
        } else if (o.rfind("edge=", 0) == 0) {
            s.edge_samples = int(parsePositive(o.substr(5), "setting edge", text));
        } else if (o.rfind("inputs=", 0) == 0) {
            s.inputs = std::size_t(parsePositive(o.substr(7), "setting inputs", text));
        } else {
            throw Error("", "setting", text, "unknown option '" + o + "'");
        }
    }
    return s;
}

RadiusChoice resolveRadius(const Setting& setting, const std::vector<Camera>& inputs,
                           const std::vector<Camera>& views) {
    if (setting.autoRadius()) return chooseAutoRadius(inputs, views, setting.falloff);
    RadiusChoice choice;
    choice.spacing = medianNeighbourSpacing(inputs);
    choice.base = baseRadiusFactor(setting.falloff) * choice.spacing;
    choice.radius =
        setting.radius_factor > 0 ? setting.radius_factor * choice.spacing : setting.radius_metres;
    return choice;
}

// --- Figures -----------------------------------------------------------------------------------

Quality measure(const Film& film, const View& truth) {
    if (film.width() != truth.color.width || film.height() != truth.color.height) {
        throw Error("", "ground truth", truth.camera().name, "differs in size from the render");
    }
    const Image prediction = srgbEncoded(film.rgb), reference = srgbEncoded(truth.color);
    Quality q;
    q.psnr = psnr8(prediction, reference);
    q.psnr_valid = psnr8(prediction, reference, film.holes);
    q.hole_fraction = film.holeFraction();
    q.ssim = ssim8(prediction, reference);
    q.depth_rel_median = depthError(film.depth, truth.depth, film.holes).rel_median;
    return q;
}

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

// --- Running one setting -----------------------------------------------------------------------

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

MeanStd SettingRun::figure(double Quality::*member) const {
    std::vector<double> values;
    for (const ViewRun& v : views) {
        if (v.quality && std::isfinite((*v.quality).*member))
            values.push_back((*v.quality).*member);
    }
    return meanStd(values);
}

SettingRun runSetting(const LightField& light_field, const std::vector<Camera>& views,
                      const std::vector<const View*>& truths, const Setting& setting,
                      const RunOptions& options) {
    SettingRun run;
    run.setting = setting;
    run.threads = machineInfo().threads;
    Stopwatch radius_clock;
    run.radius = resolveRadius(setting, light_field.cameras(), views);
    run.radius_seconds = radius_clock.seconds();

    BlendSettings blend;
    blend.window.falloff = setting.falloff;
    blend.window.radius = run.radius.radius;
    std::unique_ptr<Renderer> renderer;
    const RayRenderer* ray = nullptr;
    // The caller keeps the light field alive for the run: shared without ownership.
    const std::shared_ptr<const LightField> shared(std::shared_ptr<void>(), &light_field);
    Stopwatch build_clock;
    if (setting.isRay()) {
        RaySettings rs;
        rs.blend = blend;
        rs.max_memory_bytes = options.max_memory_bytes;
        rs.edge_samples_per_axis = setting.edge_samples;
        auto r = std::make_unique<RayRenderer>(shared, rs);
        r->prepare(views);
        ray = r.get();
        renderer = std::move(r);
    } else {
        renderer = std::make_unique<ForwardWarper>(shared, blend, setting.rounding);
    }
    run.build_seconds = build_clock.seconds();

    const double inf = std::numeric_limits<double>::infinity();
    run.views.resize(views.size());
    for (std::size_t i = 0; i < views.size(); ++i) {
        run.views[i].name = views[i].name;
        run.views[i].pixels = std::size_t(views[i].width) * views[i].height;
        run.views[i].seconds = run.views[i].trace_seconds = inf;
        run.views[i].cpu_seconds = run.views[i].trace_cpu_seconds = inf;
    }
    const int repeats = std::max(1, options.repeats);
    for (int rep = 0; rep < repeats; ++rep) {
        for (std::size_t i = 0; i < views.size(); ++i) {
            ViewRun& out = run.views[i];
            if (ray && options.trace) {
                const RenderStats before = ray->stats();
                const double cpu = cpuSeconds();
                Stopwatch clock;
                const std::size_t hits = ray->traceOnly(views[i]);
                out.trace_seconds = std::min(out.trace_seconds, clock.seconds());
                out.trace_cpu_seconds = std::min(out.trace_cpu_seconds, cpuSeconds() - cpu);
                if (rep == 0) {
                    const RenderStats after = ray->stats();
                    run.rays += after.rays - before.rays;
                    run.queries += after.camera_rays - before.camera_rays;
                }
                (void)hits;
            }
            const double cpu = cpuSeconds();
            Stopwatch clock;
            const Film film = renderer->render(views[i]);
            out.seconds = std::min(out.seconds, clock.seconds());
            out.cpu_seconds = std::min(out.cpu_seconds, cpuSeconds() - cpu);
            if (rep == repeats - 1 && i < truths.size() && truths[i]) {
                out.quality = measure(film, *truths[i]);
            }
        }
    }
    for (ViewRun& v : run.views) {
        if (!std::isfinite(v.trace_seconds)) v.trace_seconds = std::nan("");
        if (!std::isfinite(v.trace_cpu_seconds)) v.trace_cpu_seconds = std::nan("");
    }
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
        const LightField subset = nearestInputs(light_field, views[i], setting.inputs);
        const SettingRun one = runSetting(
            subset, {views[i]}, {i < truths.size() ? truths[i] : nullptr}, setting, options);
        total.threads = one.threads;
        total.radius = one.radius;
        radius_sum += one.radius.radius;
        total.radius_seconds += one.radius_seconds;
        total.build_seconds += one.build_seconds;
        total.views.push_back(one.views.front());
        total.rays += one.rays;
        total.queries += one.queries;
        total.stats.rays += one.stats.rays;
        total.stats.camera_rays += one.stats.camera_rays;
        total.stats.scene_builds += one.stats.scene_builds;
        total.stats.surfels += one.stats.surfels;
        total.stats.build_seconds += one.stats.build_seconds;
        total.stats.scene_bytes_peak =
            std::max(total.stats.scene_bytes_peak, one.stats.scene_bytes_peak);
    }
    if (!views.empty()) total.radius.radius = radius_sum / double(views.size());
    return total;
}

namespace {

nlohmann::json number(double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

nlohmann::json meanStdJson(const MeanStd& m) {
    return {{"mean", number(m.mean)}, {"std", number(m.std)}, {"count", m.count}};
}

}  // namespace

nlohmann::json toJson(const SettingRun& run) {
    nlohmann::json views = nlohmann::json::array();
    for (const ViewRun& v : run.views) {
        nlohmann::json j = {{"name", v.name},
                            {"seconds", number(v.seconds)},
                            {"trace_seconds", number(v.trace_seconds)},
                            {"cpu_seconds", number(v.cpu_seconds)},
                            {"trace_cpu_seconds", number(v.trace_cpu_seconds)},
                            {"pixels", v.pixels}};
        if (v.quality) {
            j["psnr"] = number(v.quality->psnr);
            j["psnr_valid"] = number(v.quality->psnr_valid);
            j["hole_fraction"] = number(v.quality->hole_fraction);
            j["ssim"] = number(v.quality->ssim);
            j["depth_rel_median"] = number(v.quality->depth_rel_median);
        }
        views.push_back(std::move(j));
    }
    nlohmann::json j = {{"setting", run.setting.text()},
                        {"method", run.setting.method},
                        {"falloff", falloffName(run.setting.falloff)},
                        {"radius_setting", run.setting.radiusText()},
                        {"radius", run.radius.radius},
                        {"radius_spacing", run.radius.spacing},
                        {"radius_seconds", run.radius_seconds},
                        {"build_seconds", run.build_seconds},
                        {"seconds_per_view", number(run.secondsPerView())},
                        {"threads", run.threads},
                        {"psnr", meanStdJson(run.figure(&Quality::psnr))},
                        {"psnr_valid", meanStdJson(run.figure(&Quality::psnr_valid))},
                        {"hole_fraction", meanStdJson(run.figure(&Quality::hole_fraction))},
                        {"ssim", meanStdJson(run.figure(&Quality::ssim))},
                        {"depth_rel_median", meanStdJson(run.figure(&Quality::depth_rel_median))},
                        {"views", views}};
    if (run.setting.isRay()) {
        j["trace_seconds_per_view"] = number(run.traceSecondsPerView());
        j["edge_samples"] = run.setting.edge_samples;
        j["rays"] = run.rays;
        j["queries"] = run.queries;
        j["active_cameras_per_ray"] = run.activeCamerasPerRay();
        j["scene_builds"] = run.stats.scene_builds;
        j["surfels"] = run.stats.surfels;
        j["scene_bytes_peak"] = run.stats.scene_bytes_peak;
        j["scene_build_seconds"] = run.stats.build_seconds;
    } else {
        j["rounding"] = roundingName(run.setting.rounding);
    }
    if (run.setting.inputs > 0) j["inputs"] = run.setting.inputs;
    return j;
}

// --- Output ------------------------------------------------------------------------------------

std::string fixed(double value, int precision) {
    if (!std::isfinite(value)) return "-";
    char text[64];
    std::snprintf(text, sizeof text, "%.*f", precision, value);
    return text;
}

std::string markdownTable(const std::vector<std::string>& header,
                          const std::vector<std::vector<std::string>>& rows) {
    std::string out = "|";
    for (const std::string& h : header) out += " " + h + " |";
    out += "\n|";
    for (std::size_t k = 0; k < header.size(); ++k) out += k == 0 ? " --- |" : " ---: |";
    out += "\n";
    for (const auto& row : rows) {
        out += "|";
        for (const std::string& cell : row) out += " " + cell + " |";
        out += "\n";
    }
    return out;
}

std::string csvTable(const std::vector<std::string>& header,
                     const std::vector<std::vector<std::string>>& rows) {
    const auto cell = [](const std::string& text) {
        if (text.find_first_of(",\"\n") == std::string::npos) return text;
        std::string quoted = "\"";
        for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
        return quoted + "\"";
    };
    std::string out;
    for (std::size_t k = 0; k < header.size(); ++k) out += (k ? "," : "") + cell(header[k]);
    out += "\n";
    for (const auto& row : rows) {
        for (std::size_t k = 0; k < row.size(); ++k) out += (k ? "," : "") + cell(row[k]);
        out += "\n";
    }
    return out;
}

void writeText(const fs::path& file, const std::string& text) {
    if (file.has_parent_path()) fs::create_directories(file.parent_path());
    std::ofstream out(file, std::ios::binary);
    out << text;
    if (!out) throw Error(file.string(), "output", file.string(), "cannot be written");
}

namespace {

std::string xmlEscaped(const std::string& text) {
    std::string out;
    for (char c : text) {
        switch (c) {
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '&':
                out += "&amp;";
                break;
            case '"':
                out += "&quot;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

// Tick values of a linear axis over [lo, hi]: steps of 1, 2 or 5 × 10^k, about 6 of them.
std::vector<double> linearTicks(double lo, double hi) {
    const double raw = (hi - lo) / 6;
    const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    double step = magnitude;
    for (double m : {1.0, 2.0, 5.0, 10.0}) {
        step = m * magnitude;
        if (step >= raw) break;
    }
    std::vector<double> ticks;
    for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) {
        ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
    }
    return ticks;
}

// Ticks of a logarithmic axis over [lo, hi] (values, not logarithms): 1, 2, 5 × 10^k.
std::vector<double> logTicks(double lo, double hi) {
    std::vector<double> ticks;
    for (int e = int(std::floor(std::log10(lo))); e <= int(std::ceil(std::log10(hi))); ++e) {
        for (double m : {1.0, 2.0, 5.0}) {
            const double t = m * std::pow(10.0, e);
            if (t >= lo && t <= hi) ticks.push_back(t);
        }
    }
    return ticks;
}

std::string tickText(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
}

}  // namespace

std::string scatterSvg(const std::string& title, const std::string& x_label,
                       const std::string& y_label, const std::vector<PlotSeries>& series,
                       const std::vector<PlotPoint>& front, bool log_x) {
    const double width = 960, height = 560, left = 80, right = 250, top = 50, bottom = 70;
    const double plot_w = width - left - right, plot_h = height - top - bottom;
    double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
    for (const PlotSeries& s : series) {
        for (const PlotPoint& p : s.points) {
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || (log_x && !(p.x > 0))) continue;
            x_lo = std::min(x_lo, p.x), x_hi = std::max(x_hi, p.x);
            y_lo = std::min(y_lo, p.y), y_hi = std::max(y_hi, p.y);
        }
    }
    if (!std::isfinite(x_lo)) x_lo = 0.1, x_hi = 1, y_lo = 0, y_hi = 1;
    if (log_x) {
        x_lo /= 1.25, x_hi *= 1.25;
        if (x_hi / x_lo < 10) {
            const double mid = std::sqrt(x_lo * x_hi);
            x_lo = mid / std::sqrt(10.0), x_hi = mid * std::sqrt(10.0);
        }
    } else {
        const double pad = std::max(1e-9, 0.05 * (x_hi - x_lo));
        x_lo = std::max(0.0, x_lo - pad), x_hi += pad;
    }
    const double y_pad = std::max(0.25, 0.06 * (y_hi - y_lo));
    y_lo -= y_pad, y_hi += y_pad;
    const auto px = [&](double x) {
        const double f =
            log_x ? std::log(x / x_lo) / std::log(x_hi / x_lo) : (x - x_lo) / (x_hi - x_lo);
        return left + f * plot_w;
    };
    const auto py = [&](double y) { return top + (1 - (y - y_lo) / (y_hi - y_lo)) * plot_h; };

    std::ostringstream svg;
    svg.precision(5);
    svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
        << "\" font-family=\"sans-serif\" font-size=\"13\">\n"
        << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
        << "<text x=\"" << left << "\" y=\"28\" font-size=\"16\">" << xmlEscaped(title)
        << "</text>\n";
    for (double t : log_x ? logTicks(x_lo, x_hi) : linearTicks(x_lo, x_hi)) {
        svg << "<line x1=\"" << px(t) << "\" y1=\"" << top << "\" x2=\"" << px(t) << "\" y2=\""
            << top + plot_h << "\" stroke=\"#ddd\"/>\n<text x=\"" << px(t) << "\" y=\""
            << top + plot_h + 18 << "\" text-anchor=\"middle\">" << tickText(t) << "</text>\n";
    }
    for (double t : linearTicks(y_lo, y_hi)) {
        svg << "<line x1=\"" << left << "\" y1=\"" << py(t) << "\" x2=\"" << left + plot_w
            << "\" y2=\"" << py(t) << "\" stroke=\"#ddd\"/>\n<text x=\"" << left - 8 << "\" y=\""
            << py(t) + 4 << "\" text-anchor=\"end\">" << tickText(t) << "</text>\n";
    }
    svg << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << plot_w << "\" height=\""
        << plot_h << "\" fill=\"none\" stroke=\"black\"/>\n"
        << "<text x=\"" << left + plot_w / 2 << "\" y=\"" << height - 22
        << "\" text-anchor=\"middle\">" << xmlEscaped(x_label) << "</text>\n"
        << "<text transform=\"translate(22," << top + plot_h / 2
        << ") rotate(-90)\" text-anchor=\"middle\">" << xmlEscaped(y_label) << "</text>\n";
    if (front.size() > 1) {
        std::vector<PlotPoint> line = front;
        std::sort(line.begin(), line.end(),
                  [](const PlotPoint& a, const PlotPoint& b) { return a.x < b.x; });
        svg << "<polyline fill=\"none\" stroke=\"#888\" stroke-dasharray=\"5,4\" points=\"";
        for (const PlotPoint& p : line) svg << px(p.x) << "," << py(p.y) << " ";
        svg << "\"/>\n";
    }
    double legend_y = top + 10;
    for (const PlotSeries& s : series) {
        for (const PlotPoint& p : s.points) {
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || (log_x && !(p.x > 0))) continue;
            const double x = px(p.x), y = py(p.y);
            if (s.square) {
                svg << "<rect x=\"" << x - 4.5 << "\" y=\"" << y - 4.5
                    << "\" width=\"9\" height=\"9\"";
            } else {
                svg << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"5\"";
            }
            svg << " fill=\"" << s.colour << "\" fill-opacity=\"" << (p.faded ? 0.15 : 0.8)
                << "\" stroke=\"black\" "
                << "stroke-width=\"0.5\"><title>" << xmlEscaped(p.label) << "</title>"
                << (s.square ? "</rect>\n" : "</circle>\n");
        }
        const double lx = left + plot_w + 20;
        if (s.square) {
            svg << "<rect x=\"" << lx - 4.5 << "\" y=\"" << legend_y - 4.5
                << "\" width=\"9\" height=\"9\"";
        } else {
            svg << "<circle cx=\"" << lx << "\" cy=\"" << legend_y << "\" r=\"5\"";
        }
        svg << " fill=\"" << s.colour << "\" stroke=\"black\" stroke-width=\"0.5\"/>\n<text x=\""
            << lx + 12 << "\" y=\"" << legend_y + 4 << "\">" << xmlEscaped(s.name) << "</text>\n";
        legend_y += 20;
    }
    if (front.size() > 1) {
        const double lx = left + plot_w + 20;
        svg << "<line x1=\"" << lx - 8 << "\" y1=\"" << legend_y << "\" x2=\"" << lx + 8
            << "\" y2=\"" << legend_y << "\" stroke=\"#888\" stroke-dasharray=\"5,4\"/>\n<text x=\""
            << lx + 12 << "\" y=\"" << legend_y + 4 << "\">Pareto front</text>\n";
    }
    svg << "</svg>\n";
    return svg.str();
}

}  // namespace odibr::bench
