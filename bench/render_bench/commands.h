#pragma once
// The subcommands of odibr_render_bench, each in a file of its own: it adds its options to the
// program and returns what runs it once the command line is parsed.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace odibr::bench {

// What every subcommand may read once the command line is parsed.
struct Context {
    int threads = 0;      // worker threads (0 = all cores)
    std::string command;  // the command line, for the reports
};

struct Subcommand {
    CLI::App* app;
    std::function<int(const Context&)> run;
};

Subcommand addTable(CLI::App& app);
Subcommand addScale(CLI::App& app);
Subcommand addMatrix(CLI::App& app);
// `threads` is the program's own option, which a child run takes too.
Subcommand addRun(CLI::App& app, int& threads);

}  // namespace odibr::bench
