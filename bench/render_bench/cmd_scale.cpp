// scale: the table on synthetic 42 × 512² and 162 × 1024² rigs rendered in memory, with the
// memory-budget check of every ray run.

#include <memory>

#include "child_run.h"
#include "commands.h"
#include "machine.h"
#include "options.h"
#include "report.h"
#include "setting.h"
#include "tables.h"

namespace odibr::bench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct ScaleArgs {
    std::string scene = "room", out = "bench-results", large_max_memory;
    std::string small_settings =
        "ray:gaussian:auto,ray:gaussian:auto:edge=1,ray:gaussian:0.75x,warp:gaussian:auto:hybrid";
    std::string large_settings = "ray:gaussian:auto";
    std::string views = "centre", large_views = "front";
    int samples = 1, repeats = 3, large_repeats = 1;
    bool skip_large = false;
};

// Every setting of the 42-camera rig, then of the 162-camera rig.
std::vector<ChildRun> scaleRuns(const ScaleArgs& a) {
    SourceArgs small;
    small.scene = a.scene;
    small.rig = "icosphere:2:0.4";
    small.res = 512;
    small.view_res = 1024;
    small.views = a.views;
    small.samples = a.samples;
    std::vector<ChildRun> runs;
    for (const std::string& s : cli::splitList(a.small_settings)) {
        runs.push_back({small, s, "", a.repeats});
    }
    if (a.skip_large) return runs;
    SourceArgs large = small;
    large.rig = "icosphere:3:0.4";
    large.res = 1024;
    large.views = a.large_views;
    for (const std::string& s : cli::splitList(a.large_settings)) {
        runs.push_back({large, s, a.large_max_memory, a.large_repeats});
    }
    return runs;
}

struct BudgetChecks {
    json data = json::array();
    std::vector<std::vector<std::string>> rows;
};

// Whether each ray run kept its surfel scenes, and its RSS less the images, within budget.
BudgetChecks budgetChecks(const std::vector<json>& runs) {
    BudgetChecks out;
    for (const json& r : runs) {
        if (r.value("method", "") != "ray") continue;
        const double budget = num(r, "memory_budget_bytes"), scenes = num(r, "scene_bytes_peak");
        const double rss = num(r, "peak_rss_bytes");
        const double images = num(r, "light_field_bytes") + num(r, "truth_bytes");
        const bool within = scenes <= budget && rss - images <= budget;
        out.data.push_back({{"source", r.value("label", "")},
                            {"setting", r.value("setting", "")},
                            {"budget_bytes", budget},
                            {"scene_bytes_peak", scenes},
                            {"peak_rss_bytes", rss},
                            {"image_bytes", images},
                            {"within_budget", within}});
        out.rows.push_back(
            {r.value("label", ""), "`" + r.value("setting", "") + "`",
             fixed(budget / kMiB, 0) + (r.value("memory_budget_given", false) ? "" : " (default)"),
             fixed(scenes / kMiB, 0), std::to_string(r.value("scene_builds", 0)),
             fixed(images / kMiB, 0), fixed(rss / kMiB, 0), fixed((rss - images) / kMiB, 0),
             within ? "yes" : "NO"});
    }
    return out;
}

int runScale(const ScaleArgs& a, const Context& context) {
    const fs::path out(a.out);
    const std::vector<json> runs = runInChildren(scaleRuns(a), context.threads, out);
    const BudgetChecks checks = budgetChecks(runs);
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
         "Command: `" + context.command + "`"});
    report.markdown +=
        "\n## Memory budget\n\n" +
        markdownTable({"source", "setting", "budget MiB", "scene peak MiB", "scene builds",
                       "images MiB", "peak RSS MiB", "RSS − images MiB", "within budget"},
                      checks.rows) +
        "\nWithin budget: the resident surfel scenes never exceeded the budget, and the peak RSS "
        "less the input and truth images stayed below it.\n";
    writeReport(out, "scale_bench", report,
                {{"machine", toJson(machine)},
                 {"command", context.command},
                 {"budget_checks", checks.data}});
    return 0;
}

}  // namespace

Subcommand addScale(CLI::App& app) {
    auto a = std::make_shared<ScaleArgs>();
    auto* sub = app.add_subcommand(
        "scale", "The table on synthetic 42 x 512² and 162 x 1024² rigs, with a memory budget");
    sub->add_option("--scene", a->scene, "Synthetic scene")->capture_default_str();
    sub->add_option("--samples", a->samples, "Colour samples per pixel and axis")
        ->capture_default_str();
    sub->add_option("--repeats", a->repeats, "Timing repeats per view")->capture_default_str();
    sub->add_option("--large-repeats", a->large_repeats,
                    "Timing repeats per view of the 162-camera rig")
        ->capture_default_str();
    sub->add_option("--views", a->views, "42-camera rig views: centre | front")
        ->capture_default_str();
    sub->add_option("--large-views", a->large_views, "162-camera rig views")->capture_default_str();
    sub->add_option("--settings", a->small_settings, "42-camera rig settings")
        ->capture_default_str();
    sub->add_option("--large-settings", a->large_settings, "162-camera rig settings")
        ->capture_default_str();
    sub->add_option("--large-max-memory", a->large_max_memory,
                    "Scene budget of the 162-camera rig, e.g. 3G (default: the renderer's)");
    sub->add_flag("--skip-large", a->skip_large, "Only the 42-camera rig");
    sub->add_option("--out", a->out, "Output folder")->capture_default_str();
    return {sub, [a](const Context& context) { return runScale(*a, context); }};
}

}  // namespace odibr::bench
