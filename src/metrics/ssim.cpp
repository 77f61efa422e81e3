// Mean SSIM with the gaussian window of Wang et al. (2004), computed separably: for each
// output row the window's column sums first, then the row sums.

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "odibr/metrics.h"

namespace odibr {
namespace {

using Window1d = std::array<double, kSsimWindow>;

// The 2-D window exp(−(u² + v²) / 2σ²) / Σ is the outer product of this 1-D one.
Window1d gaussianWindow1d() {
    Window1d g{};
    double sum = 0;
    for (int k = 0; k < kSsimWindow; ++k) {
        const double u = k - kSsimWindow / 2;
        g[k] = std::exp(-u * u / (2.0 * kSsimSigma * kSsimSigma));
        sum += g[k];
    }
    for (double& v : g) v /= sum;
    return g;
}

// Local moments: Σw·x, Σw·y, Σw·x², Σw·y², Σw·xy.
constexpr int kMoments = 5;

}  // namespace

double ssim(const Luma8& x, const Luma8& y) {
    if (x.width != y.width || x.height != y.height) {
        throw std::invalid_argument("ssim: images differ in size");
    }
    const int out_w = x.width - kSsimWindow + 1, out_h = x.height - kSsimWindow + 1;
    if (out_w < 1 || out_h < 1) return std::numeric_limits<double>::quiet_NaN();

    const Window1d g = gaussianWindow1d();
    const double c1 = (kSsimK1 * kSsimL) * (kSsimK1 * kSsimL);
    const double c2 = (kSsimK2 * kSsimL) * (kSsimK2 * kSsimL);
    const int w = x.width;
    std::vector<double> row_sums(std::size_t(out_h), 0.0);

    tbb::parallel_for(tbb::blocked_range<int>(0, out_h), [&](const tbb::blocked_range<int>& rows) {
        // Column sums of the window for one output row, moment-major.
        std::vector<double> column(std::size_t(kMoments) * w);
        for (int oy = rows.begin(); oy != rows.end(); ++oy) {
            std::fill(column.begin(), column.end(), 0.0);
            for (int k = 0; k < kSsimWindow; ++k) {
                const std::uint8_t* xs = &x.values[std::size_t(oy + k) * w];
                const std::uint8_t* ys = &y.values[std::size_t(oy + k) * w];
                for (int i = 0; i < w; ++i) {
                    const double a = xs[i], b = ys[i];
                    column[0 * w + i] += g[k] * a;
                    column[1 * w + i] += g[k] * b;
                    column[2 * w + i] += g[k] * a * a;
                    column[3 * w + i] += g[k] * b * b;
                    column[4 * w + i] += g[k] * a * b;
                }
            }
            double sum = 0;
            for (int ox = 0; ox < out_w; ++ox) {
                double m[kMoments] = {0, 0, 0, 0, 0};
                for (int q = 0; q < kMoments; ++q) {
                    for (int k = 0; k < kSsimWindow; ++k) m[q] += g[k] * column[q * w + ox + k];
                }
                const double mu_x = m[0], mu_y = m[1];
                const double var_x = m[2] - mu_x * mu_x, var_y = m[3] - mu_y * mu_y;
                const double cov = m[4] - mu_x * mu_y;
                sum += ((2 * mu_x * mu_y + c1) * (2 * cov + c2)) /
                       ((mu_x * mu_x + mu_y * mu_y + c1) * (var_x + var_y + c2));
            }
            row_sums[std::size_t(oy)] = sum;
        }
    });
    // Summed in row order whatever the thread schedule.
    double total = 0;
    for (double s : row_sums) total += s;
    return total / (double(out_w) * double(out_h));
}

double ssim8(const Image& prediction, const Image& reference) {
    if (prediction.width != reference.width || prediction.height != reference.height) {
        throw std::invalid_argument("ssim8: images differ in size");
    }
    return ssim(luma8(prediction), luma8(reference));
}

}  // namespace odibr
