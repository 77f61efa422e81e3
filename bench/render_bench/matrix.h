#pragma once
// The speed-versus-error matrix: what it measures (matrix_runs.cpp), its tables
// (matrix_tables.cpp) and plots (matrix_plots.cpp); cmd_matrix.cpp runs it.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "machine.h"
#include "setting_run.h"
#include "source.h"

namespace odibr::bench {

struct MatrixArgs {
    SourceArgs source;
    std::string out = "bench-results/speed_vs_error";
    std::string radii = "auto,0.625x,0.75x,1x,1.5x,2x,3x";
    std::string roundings = "nearest,four,hybrid";
    std::string inputs = "4,8,16";
    std::string rings_scene = "room", rings_rig = "icosphere:2:0.4";
    int rings_res = 256, rings_samples = 2;
    double rings_fov = 110;
    double max_holes = 0.01, tolerance_db = 0.25;
    int repeats = 1;
};

// One row of the tables: a setting's run under one protocol, or a group of its views.
struct MatrixRow {
    std::string protocol;  // centre | inputs | rings
    std::string group;     // ring name for rings
    SettingRun run;
    std::vector<std::size_t> view_subset;  // indices into run.views (empty: all)

    [[nodiscard]] std::vector<const ViewRun*> views() const;
    [[nodiscard]] MeanStd figure(double ViewFigures::*member) const;
    [[nodiscard]] double psnrValid() const { return figure(&ViewFigures::psnr_valid).mean; }
    [[nodiscard]] double holeFraction() const { return figure(&ViewFigures::hole_fraction).mean; }
    [[nodiscard]] double secondsPerView() const;
    [[nodiscard]] double cpuSecondsPerView() const;
    [[nodiscard]] double setupSeconds() const { return run.radius_seconds + run.build_seconds; }
};

// Every row the protocols produced, with what the tables say about them.
struct MatrixRuns {
    std::vector<MatrixRow> rows;
    std::vector<Camera> centre_views;
    std::string centre_note;                    // when no view lies at the rig centre
    std::string rings_note, rings_description;  // the note when the rings were skipped
    [[nodiscard]] std::vector<const MatrixRow*> protocol(const std::string& name) const;
};

[[nodiscard]] MatrixRuns runMatrixProtocols(const MatrixArgs& args, const Loaded& data);

// The best speed for error among the centre rows with few holes: the Pareto front of CPU
// seconds per view against psnr_valid, and its fastest row within the tolerance of the best.
struct BestSpeed {
    std::vector<const MatrixRow*> eligible, front;
    double top_psnr_valid = -1e9;
    const MatrixRow* choice = nullptr;
};
[[nodiscard]] BestSpeed bestSpeedForError(const MatrixArgs& args, const MatrixRuns& runs);

// The matrix as markdown, CSV and the JSON rows.
[[nodiscard]] std::string matrixMarkdown(const MatrixArgs& args, const Loaded& data,
                                         const MatrixRuns& runs, const BestSpeed& best,
                                         const MachineInfo& machine, const std::string& command);
[[nodiscard]] std::string matrixCsv(const MatrixRuns& runs);
[[nodiscard]] nlohmann::json matrixJsonRows(const MatrixRuns& runs);
[[nodiscard]] nlohmann::json bestJson(const BestSpeed& best);

// speed_vs_error.svg and speed_vs_error_inputs.svg in `out`.
void writeMatrixPlots(const MatrixArgs& args, const std::string& label, const MatrixRuns& runs,
                      const BestSpeed& best);

}  // namespace odibr::bench
