// odibr_render_bench: time beside error for odibr's renderers.
//
//   table   per setting (ray, warp, ...) on a light field with ground truth: setup seconds
//           (loading and scene builds), seconds per view, trace-only seconds per view, Mrays/s,
//           active cameras per ray, peak RSS and psnr_valid / holes against the truth, with
//           the ratios render/trace-only and ray/warp. Every setting runs in a process of its
//           own, so that its peak RSS is its own.
//   scale   the same table on synthetic rigs rendered in memory: 42 × 512² cameras rendering
//           1024² views, and 162 × 1024² cameras under a memory budget.
//   matrix  speed versus error: method × fall-off × radius × rounding at the rig centre, the
//           four directions at the centre, the number of input cameras per view, and views on
//           rings inside the rig on a synthetic scene; CSV, markdown, JSON and SVG plots.
//   run     one setting, as the table runs it (JSON out).

#include <tbb/global_control.h>

#include <iostream>
#include <memory>
#include <vector>

#include "commands.h"
#include "odibr/error.h"

namespace {

std::string commandLine(int argc, char** argv) {
    std::string text = "odibr_render_bench";
    for (int k = 1; k < argc; ++k) text += std::string(" ") + argv[k];
    return text;
}

}  // namespace

int main(int argc, char** argv) {
    using namespace odibr::bench;
    CLI::App app{"odibr_render_bench: time beside error for odibr's renderers"};
    app.require_subcommand(1);
    Context context;
    app.add_option("--threads", context.threads, "Worker threads (0 = all cores)")
        ->capture_default_str();
    const std::vector<Subcommand> subcommands = {addTable(app), addScale(app), addMatrix(app),
                                                 addRun(app, context.threads)};
    CLI11_PARSE(app, argc, argv);
    std::unique_ptr<tbb::global_control> limit;
    if (context.threads > 0) {
        limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                      std::size_t(context.threads));
    }
    context.command = commandLine(argc, argv);
    try {
        for (const Subcommand& sub : subcommands) {
            if (sub.app->parsed()) return sub.run(context);
        }
    } catch (const odibr::Error& e) {
        std::cerr << "odibr_render_bench: error: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "odibr_render_bench: internal error: " << e.what() << "\n";
        return 1;
    }
    return 2;
}
