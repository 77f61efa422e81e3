// table: per setting, setup, s/view, trace-only, Mrays/s, RSS and psnr against the truth, each
// setting in a process of its own.

#include <memory>

#include "child_run.h"
#include "commands.h"
#include "machine.h"
#include "odibr/camera_json.h"
#include "odibr/lightfield.h"
#include "options.h"
#include "report.h"
#include "setting.h"

namespace odibr::bench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct TableArgs {
    SourceArgs source;
    std::string settings =
        "ray:gaussian:auto,ray:gaussian:auto:edge=1,ray:linear:auto,warp:gaussian:auto:hybrid,"
        "warp:linear:auto:hybrid";
    std::string out = "bench-results", max_memory;
    int repeats = 3;
};

// The source every run reads, its bad input failing here rather than in every run.
SourceArgs checkedSource(const TableArgs& a) {
    for (const std::string& s : cli::splitList(a.settings)) (void)parseSetting(s);
    SourceArgs source = a.source;
    if (source.light_field.empty() && source.scene.empty()) {
        source.light_field = defaultLightField().string();
    }
    if (!source.light_field.empty()) (void)readCameraList(cameraFileOf(source.light_field));
    return source;
}

int runTable(const TableArgs& a, const Context& context) {
    const SourceArgs source = checkedSource(a);
    std::vector<ChildRun> children;
    for (const std::string& s : cli::splitList(a.settings)) {
        children.push_back({source, s, a.max_memory, a.repeats});
    }
    const fs::path out(a.out);
    const std::vector<json> runs = runInChildren(children, context.threads, out);
    const MachineInfo machine = machineInfo();
    const json& first = runs.front();
    const Report report = reportTable(
        runs, "Render benchmark: " + first.value("label", ""),
        {"Machine: " + machineLine(machine),
         "Light field: `" + first.value("source", "") + "` (" +
             std::to_string(first.value("input_cameras", 0)) + " inputs, " +
             first.value("input_resolution", "") + "), " + std::to_string(first["views"].size()) +
             " ground-truth views, fastest of " + std::to_string(a.repeats) + " repeats",
         "Command: `" + context.command + "`"});
    writeReport(out, "render_bench", report,
                {{"machine", toJson(machine)}, {"command", context.command}});
    return 0;
}

}  // namespace

Subcommand addTable(CLI::App& app) {
    auto args = std::make_shared<TableArgs>();
    auto* sub = app.add_subcommand(
        "table", "Per setting: setup, s/view, trace-only, Mrays/s, RSS, psnr against gt");
    args->source.addTo(*sub);
    sub->add_option("--settings", args->settings, "Settings, comma-separated")
        ->capture_default_str();
    sub->add_option("--repeats", args->repeats, "Timing repeats per view")->capture_default_str();
    sub->add_option("--max-memory", args->max_memory, "Scene budget, e.g. 4G");
    sub->add_option("--out", args->out, "Output folder")->capture_default_str();
    return {sub, [args](const Context& context) { return runTable(*args, context); }};
}

}  // namespace odibr::bench
