#pragma once
// Scatter plots of the benchmarks as SVG.

#include <string>
#include <vector>

namespace odibr::bench {

struct PlotPoint {
    double x, y;
    std::string label;   // shown on hover
    bool faded = false;  // drawn pale (e.g. a setting outside a constraint)
};
struct PlotSeries {
    std::string name;
    std::string colour;   // SVG colour
    bool square = false;  // marker: square, else circle
    std::vector<PlotPoint> points;
};
// A scatter plot as SVG: logarithmic x axis when log_x, linear y axis; `front` (may be empty)
// is drawn as a line through its points in x order.
[[nodiscard]] std::string scatterSvg(const std::string& title, const std::string& x_label,
                                     const std::string& y_label,
                                     const std::vector<PlotSeries>& series,
                                     const std::vector<PlotPoint>& front, bool log_x);

}  // namespace odibr::bench
