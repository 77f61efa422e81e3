#include <cmath>
#include <limits>

#include "metrics/image_pair.h"
#include "odibr/metrics.h"

namespace odibr {

double psnr8(const Image& prediction, const Image& reference,
             const std::vector<std::uint8_t>& excluded) {
    metrics_detail::requireSamePixels("psnr8", prediction, reference, 3, excluded);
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
