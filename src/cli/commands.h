#pragma once
// The odibr subcommands. Each registers itself and its options on the application; `run` is
// called once the command line has been parsed.

#include <CLI/CLI.hpp>
#include <functional>

namespace odibr::cli {

struct Subcommand {
    CLI::App* app;
    std::function<int()> run;
};

Subcommand addInfo(CLI::App& app);
Subcommand addRender(CLI::App& app);
Subcommand addEval(CLI::App& app);
Subcommand addRig(CLI::App& app);
Subcommand addSynth(CLI::App& app);
Subcommand addLattice(CLI::App& app);
Subcommand addCoverage(CLI::App& app);
Subcommand addExtend(CLI::App& app);
Subcommand addPlay(CLI::App& app);
Subcommand addAnalyze(CLI::App& app);
Subcommand addConvert(CLI::App& app);
Subcommand addBlender(CLI::App& app);

}  // namespace odibr::cli
