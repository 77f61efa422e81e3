#pragma once
// Depth-map conventions. Internally depth is float metres (planar z for perspective, distance
// for equirectangular); integer files store the MPEG normalized inverse depth
//   q = (1/z − 1/far) / (1/near − 1/far) · (2^bits − 1)
// or, on request, a linear quantization q = (z − near) / (far − near) · (2^bits − 1).

#include <cmath>
#include <cstdint>

namespace odibr {

enum class DepthQuantization { Inverse, Linear };

// Depths outside this range are not trusted as geometry.
constexpr float kMinValidDepth = 1e-6f;
constexpr float kMaxValidDepth = 1e8f;

// Invalid depth (0, negative, NaN, Inf, absurdly large) produces no sample.
[[nodiscard]] inline bool isValidDepth(float z) {
    return z >= kMinValidDepth && z <= kMaxValidDepth;  // false for NaN
}

[[nodiscard]] double dequantizeDepth(std::uint32_t level, int bits, double near, double far,
                                     DepthQuantization quantization);
[[nodiscard]] std::uint32_t quantizeDepth(double z, int bits, double near, double far,
                                          DepthQuantization quantization);
// The code a depth map stores for a depth: 0 for invalid depth. Where the map declares invalid
// depth (HasInvalidDepth), code 0 means "no depth", so a valid depth that would quantise to it
// (at or beyond far; at or before near, linearly) takes code 1.
[[nodiscard]] std::uint32_t depthCode(float z, int bits, double near, double far,
                                      DepthQuantization quantization, bool has_invalid_depth);

}  // namespace odibr
