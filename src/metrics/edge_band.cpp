#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "odibr/depth_codec.h"
#include "odibr/metrics.h"

namespace odibr {

namespace {

bool isDepthEdge(float a, float b) {
    const bool valid_a = isValidDepth(a), valid_b = isValidDepth(b);
    if (valid_a != valid_b) return true;
    return valid_a && std::abs(double(a) - b) > kEdgeBandJump * std::min(a, b);
}

}  // namespace

std::vector<std::uint8_t> depthEdgeBand(const Image& depth) {
    if (depth.channels != 1) throw std::invalid_argument("depthEdgeBand: expected one channel");
    std::vector<std::uint8_t> band(depth.pixelCount(), 0);
    // Each pair of neighbours once (right, down-left, down, down-right), marking both.
    constexpr int kSteps[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
    for (int y = 0; y < depth.height; ++y) {
        for (int x = 0; x < depth.width; ++x) {
            for (const auto& step : kSteps) {
                const int nx = x + step[0], ny = y + step[1];
                if (nx < 0 || nx >= depth.width || ny >= depth.height) continue;
                if (!isDepthEdge(depth.at(x, y), depth.at(nx, ny))) continue;
                band[std::size_t(y) * depth.width + x] = 1;
                band[std::size_t(ny) * depth.width + nx] = 1;
            }
        }
    }
    return band;
}

}  // namespace odibr
