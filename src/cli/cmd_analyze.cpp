// odibr analyze LIGHTFIELD --out DIR: finds the view-dependent pixels of every input (mirrors,
// glass, water) and their parallax depth, and writes them where `render --layers DIR` reuses
// them.

#include <chrono>
#include <cstdio>

#include "commands.h"
#include "odibr/error.h"
#include "odibr/lightfield.h"
#include "odibr/view_dependent.h"

namespace odibr::cli {

Subcommand addAnalyze(CLI::App& app) {
    struct Args {
        std::string light_field, out;
        std::vector<std::string> inputs;
        AnalysisSettings settings;
    };
    auto args = std::make_shared<Args>();
    auto* sub = app.add_subcommand(
        "analyze", "Find the inputs' view-dependent pixels and their parallax depth");
    sub->add_option("LIGHTFIELD", args->light_field, "Folder with cameras.json (or the JSON file)")
        ->required();
    sub->add_option("--out", args->out, "Folder for the per-camera analysis files")->required();
    sub->add_option("--inputs", args->inputs, "Analyse only these input cameras")->delimiter(',');
    AnalysisSettings& s = args->settings;
    sub->add_option("--neighbours", s.neighbours, "Nearest inputs each camera is compared with")
        ->capture_default_str()
        ->check(CLI::Range(2, 64));
    sub->add_option("--steps", s.depth_steps, "Depths swept along each ray")
        ->capture_default_str()
        ->check(CLI::Range(4, 512));
    sub->add_option("--grow", s.grow_px, "Growth of the flag along its surface (px at 256 wide)")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 256.0));
    sub->add_option("--shrink", s.shrink_px, "Pull-in of the flag's border (px at 256 wide)")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 64.0));
    return {sub, [args]() {
                const LightField lf = loadLightField(args->light_field);
                std::vector<int> cameras;
                for (const std::string& name : args->inputs) {
                    const std::size_t before = cameras.size();
                    for (std::size_t i = 0; i < lf.views.size(); ++i) {
                        if (lf.views[i].camera().name == name) cameras.push_back(int(i));
                    }
                    if (cameras.size() == before) {
                        throw Error(args->light_field, "--inputs", name,
                                    "no input camera of that name");
                    }
                }
                const auto start = std::chrono::steady_clock::now();
                const std::vector<ParallaxLayer> layers = analyzeViews(lf, cameras, args->settings);
                const double seconds =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
                writeParallaxLayers(args->out, lf, layers);
                std::size_t flagged_cameras = 0;
                for (std::size_t i = 0; i < layers.size(); ++i) {
                    if (layers[i].empty()) continue;
                    ++flagged_cameras;
                    std::printf("%-16s flagged %6.2f %%\n", lf.views[i].camera().name.c_str(),
                                100.0 * double(layers[i].flaggedPixels()) /
                                    double(layers[i].flag.pixelCount()));
                }
                std::printf(
                    "%zu of %zu cameras analysed in %.3f s, %zu with flagged pixels -> %s\n",
                    cameras.empty() ? lf.views.size() : cameras.size(), lf.views.size(), seconds,
                    flagged_cameras, args->out.c_str());
                return 0;
            }};
}

}  // namespace odibr::cli
