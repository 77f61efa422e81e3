#include <cmath>
#include <limits>

#include "metrics/image_pair.h"
#include "odibr/metrics.h"

namespace odibr {

std::vector<double> erpRowWeights(const Camera& camera) {
    if (camera.projection != Projection::Equirectangular) return {};
    constexpr double kPi = 3.14159265358979323846;
    std::vector<double> weights(std::size_t(std::max(camera.height, 0)));
    const double span = camera.ver_max_deg - camera.ver_min_deg;
    for (int j = 0; j < camera.height; ++j) {
        const double latitude = camera.ver_max_deg - (j + 0.5) / camera.height * span;
        // Non-negative even if a range reaches past a pole.
        weights[std::size_t(j)] = std::max(0.0, std::cos(latitude * kPi / 180.0));
    }
    return weights;
}

double wsPsnr8(const Image& prediction, const Image& reference, const Camera& camera) {
    metrics_detail::requireSamePixels("wsPsnr8", prediction, reference, 3);
    const std::vector<double> weights = erpRowWeights(camera);
    if (weights.empty()) return std::numeric_limits<double>::quiet_NaN();
    if (int(weights.size()) != prediction.height) {
        throw std::invalid_argument("wsPsnr8: camera and image differ in height");
    }
    double weighted_sum = 0, weight_total = 0;
    for (int j = 0; j < prediction.height; ++j) {
        const float* p = prediction.row(j);
        const float* r = reference.row(j);
        std::int64_t row_sum = 0;  // exact: at most 255² · 3 · 2^16 per row
        for (int i = 0; i < prediction.width; ++i) {
            for (int c = 0; c < 3; ++c) {
                const int d = quantize8(p[i * prediction.channels + c]) -
                              quantize8(r[i * reference.channels + c]);
                row_sum += d * d;
            }
        }
        weighted_sum += weights[std::size_t(j)] * double(row_sum);
        weight_total += weights[std::size_t(j)] * 3.0 * prediction.width;
    }
    if (weight_total <= 0) return std::numeric_limits<double>::quiet_NaN();
    if (weighted_sum == 0) return kMaxPsnr;
    return std::min(kMaxPsnr, 10.0 * std::log10(255.0 * 255.0 * weight_total / weighted_sum));
}

}  // namespace odibr
