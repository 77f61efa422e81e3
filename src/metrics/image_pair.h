#pragma once
// Argument checks shared by the metrics.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "odibr/image.h"

namespace odibr::metrics_detail {

// Throws std::invalid_argument unless both images have the same size, at least
// `min_channels` channels each, and `mask` is empty or has one entry per pixel.
inline void requireSamePixels(const char* metric, const Image& a, const Image& b, int min_channels,
                              const std::vector<std::uint8_t>& mask = {}) {
    if (a.width != b.width || a.height != b.height) {
        throw std::invalid_argument(std::string(metric) + ": images differ in size");
    }
    if (a.channels < min_channels || b.channels < min_channels) {
        throw std::invalid_argument(std::string(metric) + ": too few channels");
    }
    if (!mask.empty() && mask.size() != a.pixelCount()) {
        throw std::invalid_argument(std::string(metric) + ": mask size differs from the image");
    }
}

}  // namespace odibr::metrics_detail
