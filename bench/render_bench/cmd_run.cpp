// run: one setting on one source, its result as JSON; table and scale run each setting so.

#include <cstdio>
#include <memory>

#include "commands.h"
#include "data.h"
#include "machine.h"
#include "odibr/render.h"
#include "options.h"
#include "report.h"
#include "run_json.h"
#include "source.h"
#include "tables.h"

namespace odibr::bench {

using nlohmann::json;

namespace {

struct RunArgs {
    SourceArgs source;
    std::string setting = "ray", json_file, max_memory;
    int repeats = 3;
};

// What the table reads beside the run itself: the source, memory and the machine.
void addContext(json& j, const RunArgs& a, const Loaded& data, const SettingRun& run,
                std::size_t max_memory_bytes) {
    j["source"] = data.description;
    j["label"] = data.label;
    j["input_cameras"] = data.light_field->views.size();
    j["input_resolution"] = data.input_resolution;
    j["load_seconds"] = data.load_seconds;
    j["truth_seconds"] = data.truth_seconds;
    j["setup_seconds"] = data.load_seconds + run.radius_seconds + run.build_seconds;
    j["light_field_bytes"] = lightFieldBytes(*data.light_field);
    j["truth_bytes"] = lightFieldBytes(*data.truth);
    j["memory_budget_bytes"] = max_memory_bytes ? max_memory_bytes : defaultMemoryBudget();
    j["memory_budget_given"] = max_memory_bytes > 0;
    j["peak_rss_bytes"] = peakRssBytes();
    j["repeats"] = a.repeats;
    j["machine"] = toJson(machineInfo());
}

json runOne(const RunArgs& a) {
    const Setting setting = parseSetting(a.setting);
    const Loaded data = loadSource(a.source);
    RunOptions options;
    options.repeats = a.repeats;
    options.max_memory_bytes = cli::parseMemorySize(a.max_memory);
    const SettingRun run =
        setting.inputs > 0
            ? runSettingPerView(*data.light_field, data.views, data.truths(), setting, options)
            : runSetting(data.light_field, data.views, data.truths(), setting, options);
    json j = toJson(run);
    addContext(j, a, data, run, options.max_memory_bytes);
    return j;
}

int runRun(const RunArgs& a) {
    const json result = runOne(a);
    writeText(a.json_file, result.dump(1) + "\n");
    std::printf("  %-34s %8.4f s/view  psnr_valid %s  peak RSS %.0f MiB\n", a.setting.c_str(),
                num(result, "seconds_per_view"), fixed(mean(result, "psnr_valid"), 3).c_str(),
                num(result, "peak_rss_bytes") / kMiB);
    return 0;
}

}  // namespace

Subcommand addRun(CLI::App& app, int& threads) {
    auto args = std::make_shared<RunArgs>();
    auto* sub = app.add_subcommand("run", "One setting, as the table runs it (JSON out)");
    args->source.addTo(*sub);
    args->source.addSynthTo(*sub);
    sub->add_option("--setting", args->setting, "Setting")->capture_default_str();
    sub->add_option("--repeats", args->repeats, "Timing repeats per view")->capture_default_str();
    sub->add_option("--max-memory", args->max_memory, "Scene budget, e.g. 4G");
    sub->add_option("--json", args->json_file, "Where to write the result")->required();
    sub->add_option("--threads", threads, "Worker threads (0 = all cores)");
    return {sub, [args](const Context&) { return runRun(*args); }};
}

}  // namespace odibr::bench
