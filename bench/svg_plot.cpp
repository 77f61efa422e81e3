#include "svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace odibr::bench {

namespace {

std::string xmlEscaped(const std::string& text) {
    std::string out;
    for (char c : text) {
        switch (c) {
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '&':
                out += "&amp;";
                break;
            case '"':
                out += "&quot;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

// Tick values of a linear axis over [lo, hi]: steps of 1, 2 or 5 × 10^k, about 6 of them.
std::vector<double> linearTicks(double lo, double hi) {
    const double raw = (hi - lo) / 6;
    const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    double step = magnitude;
    for (double m : {1.0, 2.0, 5.0, 10.0}) {
        step = m * magnitude;
        if (step >= raw) break;
    }
    std::vector<double> ticks;
    for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) {
        ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
    }
    return ticks;
}

// Ticks of a logarithmic axis over [lo, hi] (values, not logarithms): 1, 2, 5 × 10^k.
std::vector<double> logTicks(double lo, double hi) {
    std::vector<double> ticks;
    for (int e = int(std::floor(std::log10(lo))); e <= int(std::ceil(std::log10(hi))); ++e) {
        for (double m : {1.0, 2.0, 5.0}) {
            const double t = m * std::pow(10.0, e);
            if (t >= lo && t <= hi) ticks.push_back(t);
        }
    }
    return ticks;
}

std::string tickText(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
}

// The plot area and its data ranges, padded around the points.
struct Frame {
    static constexpr double width = 960, height = 560, left = 80, right = 250, top = 50,
                            bottom = 70;
    static constexpr double plot_w = width - left - right, plot_h = height - top - bottom;
    double x_lo, x_hi, y_lo, y_hi;
    bool log_x;

    [[nodiscard]] double px(double x) const {
        const double f =
            log_x ? std::log(x / x_lo) / std::log(x_hi / x_lo) : (x - x_lo) / (x_hi - x_lo);
        return left + f * plot_w;
    }
    [[nodiscard]] double py(double y) const {
        return top + (1 - (y - y_lo) / (y_hi - y_lo)) * plot_h;
    }
};

bool plottable(const PlotPoint& p, bool log_x) {
    return std::isfinite(p.x) && std::isfinite(p.y) && (!log_x || p.x > 0);
}

Frame frameOf(const std::vector<PlotSeries>& series, bool log_x) {
    double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
    for (const PlotSeries& s : series) {
        for (const PlotPoint& p : s.points) {
            if (!plottable(p, log_x)) continue;
            x_lo = std::min(x_lo, p.x), x_hi = std::max(x_hi, p.x);
            y_lo = std::min(y_lo, p.y), y_hi = std::max(y_hi, p.y);
        }
    }
    if (!std::isfinite(x_lo)) x_lo = 0.1, x_hi = 1, y_lo = 0, y_hi = 1;
    if (log_x) {
        x_lo /= 1.25, x_hi *= 1.25;
        if (x_hi / x_lo < 10) {
            const double mid = std::sqrt(x_lo * x_hi);
            x_lo = mid / std::sqrt(10.0), x_hi = mid * std::sqrt(10.0);
        }
    } else {
        const double pad = std::max(1e-9, 0.05 * (x_hi - x_lo));
        x_lo = std::max(0.0, x_lo - pad), x_hi += pad;
    }
    const double y_pad = std::max(0.25, 0.06 * (y_hi - y_lo));
    return {x_lo, x_hi, y_lo - y_pad, y_hi + y_pad, log_x};
}

// Background, title, grid with tick labels, the frame and the axis labels.
void writeAxes(std::ostringstream& svg, const Frame& f, const std::string& title,
               const std::string& x_label, const std::string& y_label) {
    const double left = Frame::left, top = Frame::top, plot_w = Frame::plot_w,
                 plot_h = Frame::plot_h;
    svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << Frame::width << "\" height=\""
        << Frame::height << "\" font-family=\"sans-serif\" font-size=\"13\">\n"
        << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
        << "<text x=\"" << left << "\" y=\"28\" font-size=\"16\">" << xmlEscaped(title)
        << "</text>\n";
    for (double t : f.log_x ? logTicks(f.x_lo, f.x_hi) : linearTicks(f.x_lo, f.x_hi)) {
        svg << "<line x1=\"" << f.px(t) << "\" y1=\"" << top << "\" x2=\"" << f.px(t) << "\" y2=\""
            << top + plot_h << "\" stroke=\"#ddd\"/>\n<text x=\"" << f.px(t) << "\" y=\""
            << top + plot_h + 18 << "\" text-anchor=\"middle\">" << tickText(t) << "</text>\n";
    }
    for (double t : linearTicks(f.y_lo, f.y_hi)) {
        svg << "<line x1=\"" << left << "\" y1=\"" << f.py(t) << "\" x2=\"" << left + plot_w
            << "\" y2=\"" << f.py(t) << "\" stroke=\"#ddd\"/>\n<text x=\"" << left - 8 << "\" y=\""
            << f.py(t) + 4 << "\" text-anchor=\"end\">" << tickText(t) << "</text>\n";
    }
    svg << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << plot_w << "\" height=\""
        << plot_h << "\" fill=\"none\" stroke=\"black\"/>\n"
        << "<text x=\"" << left + plot_w / 2 << "\" y=\"" << Frame::height - 22
        << "\" text-anchor=\"middle\">" << xmlEscaped(x_label) << "</text>\n"
        << "<text transform=\"translate(22," << top + plot_h / 2
        << ") rotate(-90)\" text-anchor=\"middle\">" << xmlEscaped(y_label) << "</text>\n";
}

// The opening of a series' marker at (x, y); the caller closes it.
void openMarker(std::ostringstream& svg, const PlotSeries& s, double x, double y) {
    if (s.square) {
        svg << "<rect x=\"" << x - 4.5 << "\" y=\"" << y - 4.5 << "\" width=\"9\" height=\"9\"";
    } else {
        svg << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"5\"";
    }
}

void writeFront(std::ostringstream& svg, const Frame& f, std::vector<PlotPoint> line) {
    std::sort(line.begin(), line.end(),
              [](const PlotPoint& a, const PlotPoint& b) { return a.x < b.x; });
    svg << "<polyline fill=\"none\" stroke=\"#888\" stroke-dasharray=\"5,4\" points=\"";
    for (const PlotPoint& p : line) svg << f.px(p.x) << "," << f.py(p.y) << " ";
    svg << "\"/>\n";
}

// A series' points and its legend entry at legend_y.
void writeSeries(std::ostringstream& svg, const Frame& f, const PlotSeries& s, double legend_y) {
    for (const PlotPoint& p : s.points) {
        if (!plottable(p, f.log_x)) continue;
        openMarker(svg, s, f.px(p.x), f.py(p.y));
        svg << " fill=\"" << s.colour << "\" fill-opacity=\"" << (p.faded ? 0.15 : 0.8)
            << "\" stroke=\"black\" "
            << "stroke-width=\"0.5\"><title>" << xmlEscaped(p.label) << "</title>"
            << (s.square ? "</rect>\n" : "</circle>\n");
    }
    const double lx = Frame::left + Frame::plot_w + 20;
    openMarker(svg, s, lx, legend_y);
    svg << " fill=\"" << s.colour << "\" stroke=\"black\" stroke-width=\"0.5\"/>\n<text x=\""
        << lx + 12 << "\" y=\"" << legend_y + 4 << "\">" << xmlEscaped(s.name) << "</text>\n";
}

void writeFrontLegend(std::ostringstream& svg, double legend_y) {
    const double lx = Frame::left + Frame::plot_w + 20;
    svg << "<line x1=\"" << lx - 8 << "\" y1=\"" << legend_y << "\" x2=\"" << lx + 8 << "\" y2=\""
        << legend_y << "\" stroke=\"#888\" stroke-dasharray=\"5,4\"/>\n<text x=\"" << lx + 12
        << "\" y=\"" << legend_y + 4 << "\">Pareto front</text>\n";
}

}  // namespace

std::string scatterSvg(const std::string& title, const std::string& x_label,
                       const std::string& y_label, const std::vector<PlotSeries>& series,
                       const std::vector<PlotPoint>& front, bool log_x) {
    const Frame frame = frameOf(series, log_x);
    std::ostringstream svg;
    svg.precision(5);
    writeAxes(svg, frame, title, x_label, y_label);
    if (front.size() > 1) writeFront(svg, frame, front);
    double legend_y = Frame::top + 10;
    for (const PlotSeries& s : series) {
        writeSeries(svg, frame, s, legend_y);
        legend_y += 20;
    }
    if (front.size() > 1) writeFrontLegend(svg, legend_y);
    svg << "</svg>\n";
    return svg.str();
}

}  // namespace odibr::bench
