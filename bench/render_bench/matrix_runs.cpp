#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "data.h"
#include "matrix.h"
#include "odibr/error.h"
#include "odibr/rig.h"
#include "odibr/synth.h"
#include "options.h"

namespace odibr::bench {

std::vector<const ViewRun*> MatrixRow::views() const {
    std::vector<const ViewRun*> out;
    if (view_subset.empty()) {
        for (const ViewRun& v : run.views) out.push_back(&v);
    } else {
        for (std::size_t i : view_subset) out.push_back(&run.views[i]);
    }
    return out;
}

MeanStd MatrixRow::figure(double ViewFigures::*member) const {
    return figureOf(views(), member);
}

namespace {

double meanOf(const std::vector<const ViewRun*>& views, double ViewRun::*member) {
    double sum = 0;
    for (const ViewRun* v : views) sum += v->*member;
    return views.empty() ? std::nan("") : sum / double(views.size());
}

}  // namespace

double MatrixRow::secondsPerView() const {
    return meanOf(views(), &ViewRun::seconds);
}

double MatrixRow::cpuSecondsPerView() const {
    return meanOf(views(), &ViewRun::cpu_seconds);
}

std::vector<const MatrixRow*> MatrixRuns::protocol(const std::string& name) const {
    std::vector<const MatrixRow*> out;
    for (const MatrixRow& r : rows) {
        if (r.protocol == name) out.push_back(&r);
    }
    return out;
}

namespace {

void progress(const MatrixRow& row) {
    std::printf("  %-7s %-10s %-34s radius %.4f  %8.4f s/view  psnr_valid %7.3f  holes %6.3f %%\n",
                row.protocol.c_str(), row.group.c_str(), row.run.setting.text().c_str(),
                row.run.radius.radius, row.secondsPerView(), row.psnrValid(),
                100 * row.holeFraction());
    std::fflush(stdout);
}

void addRow(MatrixRuns& runs, MatrixRow row) {
    runs.rows.push_back(std::move(row));
    progress(runs.rows.back());
}

// Method × fall-off × radius, and × rounding for the warper.
std::vector<Setting> matrixSettings(const MatrixArgs& a) {
    std::vector<Setting> out;
    for (const char* method : {"ray", "warp"}) {
        for (Falloff falloff : {Falloff::Gaussian, Falloff::Linear}) {
            for (const std::string& radius : cli::splitList(a.radii)) {
                const std::string base =
                    std::string(method) + ":" + falloffName(falloff) + ":" + radius;
                if (std::string(method) == "ray") {
                    out.push_back(parseSetting(base));
                } else {
                    for (const std::string& r : cli::splitList(a.roundings)) {
                        out.push_back(parseSetting(base + ":" + r));
                    }
                }
            }
        }
    }
    return out;
}

// Fall-off × radius × rounding on the views at the rig centre (every view when none is).
void runCentre(const MatrixArgs& a, const Loaded& data, const RunOptions& options,
               MatrixRuns& runs) {
    const std::vector<const View*> truths = data.truths();
    const std::vector<Camera> inputs = data.light_field->cameras();
    std::vector<std::size_t> centre_idx = centreViewIndices(data.views, rigCentre(inputs));
    if (centre_idx.empty()) {
        runs.centre_note = "no ground-truth view lies at the rig centre; every view is used";
        for (std::size_t i = 0; i < data.views.size(); ++i) centre_idx.push_back(i);
    }
    std::vector<const View*> centre_truths;
    for (std::size_t i : centre_idx) {
        runs.centre_views.push_back(data.views[i]);
        centre_truths.push_back(truths[i]);
    }
    std::printf("centre views: %zu; median input spacing %.4f m\n", runs.centre_views.size(),
                medianNeighbourSpacing(inputs));
    for (const Setting& s : matrixSettings(a)) {
        addRow(runs, {"centre",
                      "",
                      runSetting(data.light_field, runs.centre_views, centre_truths, s, options),
                      {}});
    }
}

// The number of inputs per view, on every ground-truth view.
void runInputs(const MatrixArgs& a, const Loaded& data, const RunOptions& options,
               MatrixRuns& runs) {
    const std::vector<const View*> truths = data.truths();
    std::vector<std::string> input_counts = cli::splitList(a.inputs);
    input_counts.push_back("all");
    for (const char* method : {"ray", "warp"}) {
        for (const std::string& n : input_counts) {
            Setting s = parseSetting(std::string(method) + ":gaussian:auto");
            if (n != "all") s.inputs = std::size_t(std::stoul(n));
            const bool subset = s.inputs > 0 && s.inputs < data.light_field->views.size();
            if (n != "all" && !subset) continue;
            addRow(runs,
                   {"inputs",
                    n,
                    subset ? runSettingPerView(*data.light_field, data.views, truths, s, options)
                           : runSetting(data.light_field, data.views, truths, s, options),
                    {}});
        }
    }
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

// A run over every ring position, then one row per ring of its views.
void addRingRows(MatrixRuns& runs, const SettingRun& run, const std::vector<std::string>& ring_of) {
    addRow(runs, {"rings", "all", run, {}});
    for (const std::string& g : std::set<std::string>(ring_of.begin(), ring_of.end())) {
        MatrixRow row{"rings", g, run, {}};
        for (std::size_t i = 0; i < ring_of.size(); ++i) {
            if (ring_of[i] == g) row.view_subset.push_back(i);
        }
        addRow(runs, std::move(row));
    }
}

// Views on rings inside the rig with one fixed rotation, on a synthetic scene.
void runRings(const MatrixArgs& a, const RunOptions& options, MatrixRuns& runs) {
    const SynthScene scene = makeScene(a.rings_scene);
    const RigSpec spec = parseRigSpec(a.rings_rig, "--rings-rig");
    const CameraSettings cs = perspective(a.rings_res, a.rings_fov);
    const std::vector<Camera> rig = makeRig(spec, cs);
    std::printf("rings: synthesizing %zu inputs of scene %s ...\n", rig.size(),
                a.rings_scene.c_str());
    std::fflush(stdout);
    const auto lf = std::make_shared<const LightField>(
        synthesizeLightField(scene, rig, a.rings_samples, a.rings_scene));
    std::vector<std::string> ring_of;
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
    runs.rings_description = text;
    for (const char* s : {"ray:gaussian:auto", "warp:gaussian:auto:hybrid"}) {
        addRingRows(runs, runSetting(lf, views, ring_truths, parseSetting(s), options), ring_of);
    }
}

// Rows on the Pareto front of (CPU seconds per view ↓, psnr_valid ↑), fastest first.
std::vector<const MatrixRow*> paretoFront(const std::vector<const MatrixRow*>& rows) {
    std::vector<const MatrixRow*> front;
    for (const MatrixRow* r : rows) {
        const double t = r->cpuSecondsPerView(), p = r->psnrValid();
        bool dominated = false;
        for (const MatrixRow* o : rows) {
            const double to = o->cpuSecondsPerView(), po = o->psnrValid();
            if (o != r && to <= t && po >= p && (to < t || po > p)) dominated = true;
        }
        if (!dominated) front.push_back(r);
    }
    std::sort(front.begin(), front.end(), [](const MatrixRow* x, const MatrixRow* y) {
        return x->cpuSecondsPerView() < y->cpuSecondsPerView();
    });
    return front;
}

}  // namespace

MatrixRuns runMatrixProtocols(const MatrixArgs& a, const Loaded& data) {
    if (data.truth->views.empty()) {
        throw Error(data.description, "gt", "", "the matrix needs ground-truth views (DIR/gt)");
    }
    RunOptions options;
    options.repeats = a.repeats;
    options.trace = false;
    MatrixRuns runs;
    runCentre(a, data, options, runs);
    runInputs(a, data, options, runs);
    if (a.rings_scene == "none") {
        runs.rings_note = "skipped (--rings-scene none)";
    } else {
        runRings(a, options, runs);
    }
    return runs;
}

BestSpeed bestSpeedForError(const MatrixArgs& a, const MatrixRuns& runs) {
    BestSpeed best;
    for (const MatrixRow* r : runs.protocol("centre")) {
        if (r->holeFraction() <= a.max_holes) best.eligible.push_back(r);
    }
    best.front = paretoFront(best.eligible);
    for (const MatrixRow* r : best.eligible) {
        best.top_psnr_valid = std::max(best.top_psnr_valid, r->psnrValid());
    }
    for (const MatrixRow* r : best.front) {
        if (r->psnrValid() >= best.top_psnr_valid - a.tolerance_db) {
            best.choice = r;
            break;
        }
    }
    return best;
}

}  // namespace odibr::bench
