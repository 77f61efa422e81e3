#pragma once
// A float image with interleaved channels, row-major, origin at the top-left.

#include <cstddef>
#include <vector>

namespace odibr {

struct Image {
    int width = 0;
    int height = 0;
    int channels = 0;
    std::vector<float> pixels;

    Image() = default;
    Image(int w, int h, int c, float fill = 0.0f)
        : width(w), height(h), channels(c), pixels(std::size_t(w) * h * c, fill) {}

    [[nodiscard]] bool empty() const { return pixels.empty(); }
    [[nodiscard]] std::size_t pixelCount() const { return std::size_t(width) * height; }
    [[nodiscard]] std::size_t index(int x, int y) const {
        return (std::size_t(y) * width + x) * channels;
    }
    [[nodiscard]] float& at(int x, int y, int c = 0) { return pixels[index(x, y) + c]; }
    [[nodiscard]] float at(int x, int y, int c = 0) const { return pixels[index(x, y) + c]; }
    [[nodiscard]] float* row(int y) { return pixels.data() + std::size_t(y) * width * channels; }
    [[nodiscard]] const float* row(int y) const {
        return pixels.data() + std::size_t(y) * width * channels;
    }
};

// sRGB transfer functions on [0, 1] values.
[[nodiscard]] float srgbToLinear(float encoded);
[[nodiscard]] float linearToSrgb(float linear);

}  // namespace odibr
