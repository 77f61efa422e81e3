#pragma once
// Image-quality metrics on 8-bit output, as the field reports them.

#include <cstdint>
#include <vector>

#include "odibr/image.h"

namespace odibr {

// PSNR is capped here for identical images (JSON has no infinity).
constexpr double kMaxPsnr = 100.0;

// PSNR over the RGB channels of two images holding [0, 1] values, each quantized to 8 bits
// first; pixels where `excluded` is non-zero are left out (pass an empty mask to use all).
// NaN when every pixel is excluded.
[[nodiscard]] double psnr8(const Image& prediction, const Image& reference,
                           const std::vector<std::uint8_t>& excluded = {});

}  // namespace odibr
