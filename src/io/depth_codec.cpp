#include "odibr/depth_codec.h"

#include <algorithm>

namespace odibr {

double dequantizeDepth(std::uint32_t level, int bits, double near, double far,
                       DepthQuantization quantization) {
    const double t = double(level) / double((std::uint64_t(1) << bits) - 1);
    if (quantization == DepthQuantization::Linear) return near + t * (far - near);
    return 1.0 / (t * (1.0 / near - 1.0 / far) + 1.0 / far);
}

std::uint32_t quantizeDepth(double z, int bits, double near, double far,
                            DepthQuantization quantization) {
    const double max_level = double((std::uint64_t(1) << bits) - 1);
    const double t = quantization == DepthQuantization::Linear
                         ? (z - near) / (far - near)
                         : (1.0 / z - 1.0 / far) / (1.0 / near - 1.0 / far);
    return std::uint32_t(std::lround(std::clamp(t, 0.0, 1.0) * max_level));
}

std::uint32_t depthCode(float z, int bits, double near, double far, DepthQuantization quantization,
                        bool has_invalid_depth) {
    if (!isValidDepth(z)) return 0;
    const std::uint32_t code = quantizeDepth(z, bits, near, far, quantization);
    return has_invalid_depth ? std::max(code, 1u) : code;
}

}  // namespace odibr
