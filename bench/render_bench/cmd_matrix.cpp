// matrix: speed versus error over methods, fall-offs, radii, roundings and input counts, under
// the centre, directions, inputs and rings protocols; CSV, markdown, JSON and SVG plots.

#include <iostream>
#include <memory>

#include "commands.h"
#include "matrix.h"
#include "tables.h"

namespace odibr::bench {

using nlohmann::json;

namespace {

int runMatrix(const MatrixArgs& a, const Context& context) {
    const MachineInfo machine = machineInfo();
    const Loaded data = loadSource(a.source);
    const MatrixRuns runs = runMatrixProtocols(a, data);
    const BestSpeed best = bestSpeedForError(a, runs);
    const std::string md = matrixMarkdown(a, data, runs, best, machine, context.command);
    writeMatrixPlots(a, data.label, runs, best);
    const std::filesystem::path out(a.out);
    writeText(out / "speed_vs_error.md", md);
    writeText(out / "speed_vs_error.csv", matrixCsv(runs));
    const json rings =
        runs.rings_description.empty() ? json(runs.rings_note) : json(runs.rings_description);
    writeText(out / "speed_vs_error.json", json({{"machine", toJson(machine)},
                                                 {"command", context.command},
                                                 {"light_field", data.description},
                                                 {"best_speed_for_error", bestJson(best)},
                                                 {"rings", rings},
                                                 {"rows", matrixJsonRows(runs)}})
                                                   .dump(1) +
                                               "\n");
    std::cout << "\n"
              << md << "\nwritten: " << (out / "speed_vs_error").string() << ".{md,csv,json,svg}\n";
    return 0;
}

}  // namespace

Subcommand addMatrix(CLI::App& app) {
    auto m = std::make_shared<MatrixArgs>();
    auto* sub = app.add_subcommand(
        "matrix", "Speed versus error: methods x fall-off x radius x rounding x inputs, protocols");
    m->source.addTo(*sub);
    sub->add_option("--radii", m->radii, "Radii: auto, metres or Nx (x spacing)")
        ->capture_default_str();
    sub->add_option("--roundings", m->roundings, "Warp rounding modes")->capture_default_str();
    sub->add_option("--inputs", m->inputs, "Input counts per view (all is added)")
        ->capture_default_str();
    sub->add_option("--rings-scene", m->rings_scene,
                    "Synthetic scene of the rings protocol, or none")
        ->capture_default_str();
    sub->add_option("--rings-rig", m->rings_rig, "Rig of the rings protocol")
        ->capture_default_str();
    sub->add_option("--rings-res", m->rings_res, "Resolution of the rings protocol")
        ->capture_default_str();
    sub->add_option("--rings-fov", m->rings_fov, "Field of view of the rings protocol")
        ->capture_default_str();
    sub->add_option("--rings-samples", m->rings_samples,
                    "Colour samples per pixel and axis of the rings protocol")
        ->capture_default_str();
    sub->add_option("--max-holes", m->max_holes,
                    "Largest hole fraction of a 'best speed for error' candidate")
        ->capture_default_str();
    sub->add_option("--repeats", m->repeats, "Timing repeats per view")->capture_default_str();
    sub->add_option("--out", m->out, "Output folder")->capture_default_str();
    return {sub, [m](const Context& context) { return runMatrix(*m, context); }};
}

}  // namespace odibr::bench
