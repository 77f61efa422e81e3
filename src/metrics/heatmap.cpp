// The false-colour per-pixel error image.

#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "metrics/image_pair.h"
#include "odibr/metrics.h"

namespace odibr {
namespace {

// matplotlib's viridis at t = 0, 1/8, …, 1.
constexpr std::array<std::uint8_t, 3> kViridis[9] = {
    {68, 1, 84},    {71, 45, 123}, {59, 82, 139},  {44, 114, 142}, {33, 145, 140},
    {40, 174, 128}, {94, 201, 98}, {173, 220, 48}, {253, 231, 37}};

}  // namespace

std::array<std::uint8_t, 3> viridis8(double t) {
    const double s = std::clamp(std::isnan(t) ? 0.0 : t, 0.0, 1.0) * 8.0;
    const int i = std::min(int(s), 7);
    const double f = s - i;
    std::array<std::uint8_t, 3> c{};
    for (int k = 0; k < 3; ++k) {
        const double a = kViridis[i][k], b = kViridis[i + 1][k];
        c[k] = std::uint8_t(std::lround(a + f * (b - a)));
    }
    return c;
}

Image errorHeatmap(const Image& prediction, const Image& reference,
                   const std::vector<std::uint8_t>& holes, int full_scale) {
    metrics_detail::requireSamePixels("errorHeatmap", prediction, reference, 1, holes);
    if (full_scale < 1) throw std::invalid_argument("errorHeatmap: full scale must be positive");
    // One colour per grey error.
    std::array<std::array<std::uint8_t, 3>, 256> palette{};
    for (int e = 0; e < 256; ++e) palette[std::size_t(e)] = viridis8(double(e) / full_scale);

    const Luma8 a = luma8(prediction), b = luma8(reference);
    Image out(prediction.width, prediction.height, 3);
    for (std::size_t p = 0; p < a.values.size(); ++p) {
        const bool hole = !holes.empty() && holes[p];
        const auto& c = hole ? kHeatmapHoleColor
                             : palette[std::size_t(std::abs(int(a.values[p]) - int(b.values[p])))];
        for (int k = 0; k < 3; ++k) out.pixels[p * 3 + k] = float(c[k]) / 255.0f;
    }
    return out;
}

}  // namespace odibr
