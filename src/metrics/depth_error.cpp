#include <algorithm>
#include <cmath>
#include <limits>

#include "metrics/image_pair.h"
#include "odibr/depth_codec.h"
#include "odibr/metrics.h"

namespace odibr {

double quantile(std::vector<double> values, double p) {
    if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
    const double h = double(values.size() - 1) * std::clamp(p, 0.0, 1.0);
    const std::size_t lo = std::size_t(std::floor(h));
    const auto lo_it = values.begin() + std::ptrdiff_t(lo);
    std::nth_element(values.begin(), lo_it, values.end());
    const double v_lo = *lo_it;
    if (lo + 1 >= values.size()) return v_lo;
    // The next order statistic is the smallest of those above.
    const double v_hi = *std::min_element(lo_it + 1, values.end());
    return v_lo + (h - double(lo)) * (v_hi - v_lo);
}

DepthError depthError(const Image& prediction, const Image& reference,
                      const std::vector<std::uint8_t>& holes) {
    metrics_detail::requireSamePixels("depthError", prediction, reference, 1, holes);
    std::vector<double> relative;
    relative.reserve(prediction.pixelCount());
    for (std::size_t p = 0; p < prediction.pixelCount(); ++p) {
        if (!holes.empty() && holes[p]) continue;
        const float z_pred = prediction.pixels[p * prediction.channels];
        const float z_gt = reference.pixels[p * reference.channels];
        if (!isValidDepth(z_pred) || !isValidDepth(z_gt)) continue;
        relative.push_back(std::abs(double(z_pred) - double(z_gt)) / double(z_gt));
    }
    DepthError out;
    out.pixels = relative.size();
    out.rel_median = quantile(relative, 0.5);
    out.rel_p95 = quantile(std::move(relative), 0.95);
    return out;
}

}  // namespace odibr
