#include "matrix.h"
#include "odibr/lightfield.h"
#include "run_json.h"
#include "tables.h"

namespace odibr::bench {

using nlohmann::json;

namespace {

using Rows = std::vector<std::vector<std::string>>;

std::string roundingText(const Setting& s) {
    return s.isRay() ? "-" : roundingName(s.rounding);
}

std::string header(const MatrixArgs& a, const Loaded& data, const MachineInfo& machine,
                   const std::string& command) {
    const std::vector<Camera> inputs = data.light_field->cameras();
    return "# Speed versus error: " + data.label + "\n\n" + "Machine: " + machineLine(machine) +
           "  \nLight field: `" + data.description + "` (" + std::to_string(inputs.size()) +
           " inputs, " + data.input_resolution + "), median camera spacing " +
           fixed(medianNeighbourSpacing(inputs), 4) + " m  \nCommand: `" + command +
           "`  \nTimes: one render per view" +
           (a.repeats > 1 ? " (fastest of " + std::to_string(a.repeats) + ")" : "") +
           "; s/view = wall-clock seconds, CPU s/view = CPU seconds of every thread (steadier "
           "on a shared machine; the plots and the ranking use it); setup = radius choice + "
           "renderer set-up and scene builds (loading excluded, shared). "
           "Radii: auto (DESIGN.md), metres, or Nx = N × the median camera spacing. psnr_valid "
           "excludes holes (the dissertation's maximum PSNR).\n\n";
}

std::string centreSection(const MatrixRuns& runs) {
    std::string md = "## Fall-off × radius at the rig centre (Table 6.1 protocol)\n\nViews: ";
    for (std::size_t k = 0; k < runs.centre_views.size(); ++k) {
        md += (k ? ", " : "") + runs.centre_views[k].name;
    }
    md += runs.centre_note.empty() ? "\n\n" : " (" + runs.centre_note + ")\n\n";
    Rows rows;
    for (const MatrixRow* r : runs.protocol("centre")) {
        const Setting& s = r->run.setting;
        rows.push_back(
            {s.method, falloffName(s.falloff), s.radiusText(), fixed(r->run.radius.radius, 4),
             roundingText(s), fixed(r->setupSeconds(), 2), fixed(r->secondsPerView(), 3),
             fixed(r->cpuSecondsPerView(), 3), fixed(r->psnrValid(), 2),
             fixed(r->figure(&ViewFigures::psnr).mean, 2), fixed(100 * r->holeFraction(), 2),
             fixed(r->figure(&ViewFigures::ssim).mean, 4)});
    }
    return md + markdownTable({"method", "fall-off", "radius", "radius m", "rounding", "setup s",
                               "s/view", "CPU s/view", "psnr_valid", "psnr", "holes %", "ssim"},
                              rows);
}

std::string bestSection(const MatrixArgs& a, const BestSpeed& best) {
    std::string md = "\n## Best speed for error\n\n";
    if (best.eligible.empty()) {
        return md + "No centre setting has at most " + fixed(100 * a.max_holes, 1) + " % holes.\n";
    }
    Rows rows;
    for (const MatrixRow* r : best.front) {
        rows.push_back({"`" + r->run.setting.text() + "`", fixed(r->cpuSecondsPerView(), 3),
                        fixed(r->secondsPerView(), 3), fixed(r->psnrValid(), 2),
                        fixed(100 * r->holeFraction(), 2), r == best.choice ? "**best**" : ""});
    }
    md += "Among the centre settings with at most " + fixed(100 * a.max_holes, 1) +
          " % holes, the Pareto front of CPU seconds per view against psnr_valid (CPU time "
          "ranks settings steadily on a shared machine); the best speed for error is the "
          "fastest setting within " +
          fixed(a.tolerance_db, 2) + " dB of the best psnr_valid (" +
          fixed(best.top_psnr_valid, 2) + " dB):\n\n" +
          markdownTable({"setting", "CPU s/view", "s/view", "psnr_valid", "holes %", ""}, rows);
    if (const MatrixRow* c = best.choice) {
        md += "\nBest speed for error: **`" + c->run.setting.text() + "`** — " +
              fixed(c->secondsPerView(), 3) + " s per view (" + fixed(c->cpuSecondsPerView(), 3) +
              " CPU s), psnr_valid " + fixed(c->psnrValid(), 2) + " dB, " +
              fixed(100 * c->holeFraction(), 2) + " % holes.\n";
    }
    return md;
}

// The four directions at the centre with the default settings, ray beside warp.
std::string directionsSection(const MatrixRuns& runs) {
    std::string md = "\n## Directions at the rig centre (Table 6.3 protocol), default settings\n\n";
    const MatrixRow *ray = nullptr, *warp = nullptr;
    for (const MatrixRow* r : runs.protocol("centre")) {
        const std::string t = r->run.setting.text();
        if (t == "ray:gaussian:auto") ray = r;
        if (t == "warp:gaussian:auto:hybrid") warp = r;
    }
    if (!ray || !warp) return md;
    Rows rows;
    for (std::size_t k = 0; k < runs.centre_views.size(); ++k) {
        const ViewRun &rv = ray->run.views[k], &wv = warp->run.views[k];
        if (!rv.figures || !wv.figures) continue;
        rows.push_back({rv.name, fixed(rv.figures->psnr_valid, 2),
                        fixed(100 * rv.figures->hole_fraction, 2), fixed(rv.seconds, 3),
                        fixed(wv.figures->psnr_valid, 2), fixed(100 * wv.figures->hole_fraction, 2),
                        fixed(wv.seconds, 3),
                        fixed(rv.figures->psnr_valid - wv.figures->psnr_valid, 2)});
    }
    return md + markdownTable({"view", "ray psnr_valid", "ray holes %", "ray s", "warp psnr_valid",
                               "warp holes %", "warp s", "Δ psnr_valid dB"},
                              rows);
}

std::string inputsSection(const MatrixRuns& runs) {
    std::string md =
        "\n## Number of input cameras per view (every ground-truth view)\n\nPer view, the N "
        "inputs whose axes lie closest to the view's; auto radius per view for subsets (the "
        "radius column is then the mean); setup is the total over the views.\n\n";
    Rows rows;
    for (const MatrixRow* r : runs.protocol("inputs")) {
        rows.push_back({r->run.setting.method, r->group, fixed(r->run.radius.radius, 4),
                        fixed(r->setupSeconds(), 2), fixed(r->secondsPerView(), 3),
                        fixed(r->cpuSecondsPerView(), 3), fixed(r->psnrValid(), 2),
                        fixed(r->figure(&ViewFigures::psnr).mean, 2),
                        fixed(100 * r->holeFraction(), 2)});
    }
    return md + markdownTable({"method", "inputs", "radius m", "setup s", "s/view", "CPU s/view",
                               "psnr_valid", "psnr", "holes %"},
                              rows);
}

std::string ringsSection(const MatrixRuns& runs) {
    std::string md = "\n## Views on rings inside the rig (§6.2 protocol)\n\n";
    if (!runs.rings_note.empty()) return md + "Skipped: " + runs.rings_note + "\n";
    md += runs.rings_description +
          ": the rig centre and 11 positions on each ring (10, 20, 30 cm) over a quarter "
          "sphere, one fixed rotation; auto radius over all the positions. psnr_valid as mean "
          "± sample standard deviation.\n\n";
    Rows rows;
    for (const MatrixRow* r : runs.protocol("rings")) {
        const MeanStd pv = r->figure(&ViewFigures::psnr_valid);
        rows.push_back({r->run.setting.method, r->group, std::to_string(pv.count),
                        fixed(r->run.radius.radius, 4),
                        fixed(pv.mean, 2) + " ± " + fixed(pv.std, 2),
                        fixed(100 * r->holeFraction(), 2), fixed(r->secondsPerView(), 3)});
    }
    return md + markdownTable(
                    {"method", "positions", "views", "radius m", "psnr_valid", "holes %", "s/view"},
                    rows);
}

}  // namespace

std::string matrixMarkdown(const MatrixArgs& a, const Loaded& data, const MatrixRuns& runs,
                           const BestSpeed& best, const MachineInfo& machine,
                           const std::string& command) {
    return header(a, data, machine, command) + centreSection(runs) + bestSection(a, best) +
           directionsSection(runs) + inputsSection(runs) + ringsSection(runs) +
           "\nPlots: `speed_vs_error.svg` (the centre settings; pale markers have more than " +
           fixed(100 * a.max_holes, 1) +
           " % holes), `speed_vs_error_inputs.svg` (number of inputs).\n";
}

std::string matrixCsv(const MatrixRuns& runs) {
    Rows rows;
    for (const MatrixRow& r : runs.rows) {
        const Setting& s = r.run.setting;
        const MeanStd pv = r.figure(&ViewFigures::psnr_valid);
        rows.push_back(
            {r.protocol, r.group, s.method, falloffName(s.falloff), s.radiusText(),
             fixed(r.run.radius.radius, 4), roundingText(s),
             s.inputs ? std::to_string(s.inputs) : "all", std::to_string(r.views().size()),
             fixed(r.setupSeconds(), 3), fixed(r.secondsPerView(), 4),
             fixed(r.cpuSecondsPerView(), 4), fixed(pv.mean, 3), fixed(pv.std, 3),
             fixed(r.figure(&ViewFigures::psnr).mean, 3), fixed(100 * r.holeFraction(), 3),
             fixed(r.figure(&ViewFigures::ssim).mean, 4),
             fixed(100 * r.figure(&ViewFigures::depth_rel_median).mean, 4)});
    }
    return csvTable(
        {"protocol", "group", "method", "falloff", "radius_setting", "radius_m", "rounding",
         "inputs", "views", "setup_s", "s_per_view", "cpu_s_per_view", "psnr_valid",
         "psnr_valid_std", "psnr", "hole_pct", "ssim", "depth_rel_median_pct"},
        rows);
}

json matrixJsonRows(const MatrixRuns& runs) {
    json rows = json::array();
    for (const MatrixRow& r : runs.rows) {
        json j = toJson(r.run);
        j["protocol"] = r.protocol;
        j["group"] = r.group;
        if (!r.view_subset.empty()) {
            const MeanStd pv = r.figure(&ViewFigures::psnr_valid);
            json names = json::array();
            for (const ViewRun* v : r.views()) names.push_back(v->name);
            j["group_views"] = names;
            j["group_psnr_valid"] = {{"mean", pv.mean}, {"std", pv.std}, {"count", pv.count}};
        }
        rows.push_back(std::move(j));
    }
    return rows;
}

json bestJson(const BestSpeed& best) {
    const MatrixRow* c = best.choice;
    if (!c) return nullptr;
    return {{"setting", c->run.setting.text()},
            {"s_per_view", c->secondsPerView()},
            {"cpu_s_per_view", c->cpuSecondsPerView()},
            {"psnr_valid", c->psnrValid()},
            {"hole_fraction", c->holeFraction()}};
}

}  // namespace odibr::bench
