#include "odibr/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace odibr {
namespace {

int quantize8(float v) { return int(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); }

}  // namespace

double psnr8(const Image& prediction, const Image& reference,
             const std::vector<std::uint8_t>& excluded) {
    if (prediction.width != reference.width || prediction.height != reference.height ||
        prediction.channels < 3 || reference.channels < 3) {
        throw std::invalid_argument("psnr8: images differ in size or are not RGB");
    }
    double sum = 0;
    std::size_t count = 0;
    for (std::size_t p = 0; p < prediction.pixelCount(); ++p) {
        if (!excluded.empty() && excluded[p]) continue;
        for (int c = 0; c < 3; ++c) {
            const int d = quantize8(prediction.pixels[p * prediction.channels + c]) -
                          quantize8(reference.pixels[p * reference.channels + c]);
            sum += double(d) * d;
        }
        count += 3;
    }
    if (count == 0) return std::numeric_limits<double>::quiet_NaN();
    if (sum == 0) return kMaxPsnr;
    return std::min(kMaxPsnr, 10.0 * std::log10(255.0 * 255.0 * double(count) / sum));
}

}  // namespace odibr
