#include "matrix.h"
#include "svg_plot.h"
#include "tables.h"

namespace odibr::bench {

namespace {

const char* const kCpuAxis = "CPU seconds per view, all threads (log scale)";
const char* const kPsnrAxis = "psnr_valid (dB, holes excluded)";

std::string colourOf(const std::string& method, Falloff f) {
    if (method == "ray") return f == Falloff::Gaussian ? "#1f77b4" : "#9ecae1";
    return f == Falloff::Gaussian ? "#d62728" : "#fdae6b";
}

// The centre settings, one series per method and fall-off; pale beyond the hole limit.
std::vector<PlotSeries> centreSeries(const MatrixArgs& a, const MatrixRuns& runs) {
    std::vector<PlotSeries> series;
    for (const char* method : {"ray", "warp"}) {
        for (Falloff f : {Falloff::Gaussian, Falloff::Linear}) {
            PlotSeries s;
            s.name = std::string(method) + ", " + falloffName(f);
            s.colour = colourOf(method, f);
            s.square = f == Falloff::Linear;
            for (const MatrixRow* r : runs.protocol("centre")) {
                if (r->run.setting.method != method || r->run.setting.falloff != f) continue;
                const double holes = r->holeFraction();
                s.points.push_back(
                    {r->cpuSecondsPerView(), r->psnrValid(),
                     r->run.setting.text() + ", holes " + fixed(100 * holes, 2) + " %",
                     !(holes <= a.max_holes)});
            }
            series.push_back(std::move(s));
        }
    }
    return series;
}

std::vector<PlotSeries> inputSeries(const MatrixRuns& runs) {
    std::vector<PlotSeries> series;
    for (const char* method : {"ray", "warp"}) {
        PlotSeries s;
        s.name = std::string(method) + ", gaussian auto";
        s.colour = colourOf(method, Falloff::Gaussian);
        for (const MatrixRow* r : runs.protocol("inputs")) {
            if (r->run.setting.method != method) continue;
            s.points.push_back(
                {r->cpuSecondsPerView(), r->psnrValid(), r->group + " inputs", false});
        }
        series.push_back(std::move(s));
    }
    return series;
}

}  // namespace

void writeMatrixPlots(const MatrixArgs& a, const std::string& label, const MatrixRuns& runs,
                      const BestSpeed& best) {
    std::vector<PlotPoint> front;
    for (const MatrixRow* r : best.front) {
        front.push_back({r->cpuSecondsPerView(), r->psnrValid(), "", false});
    }
    const std::filesystem::path out(a.out);
    writeText(out / "speed_vs_error.svg",
              scatterSvg("Speed versus error at the rig centre: " + label, kCpuAxis, kPsnrAxis,
                         centreSeries(a, runs), front, true));
    writeText(out / "speed_vs_error_inputs.svg",
              scatterSvg("Number of inputs per view (4, 8, 16, all): " + label, kCpuAxis, kPsnrAxis,
                         inputSeries(runs), {}, true));
}

}  // namespace odibr::bench
