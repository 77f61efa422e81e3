#include <stdexcept>

#include "odibr/metrics.h"

namespace odibr {

Luma8 luma8(const Image& image) {
    if (image.channels < 1) throw std::invalid_argument("luma8: image has no channels");
    Luma8 out;
    out.width = image.width;
    out.height = image.height;
    out.values.resize(image.pixelCount());
    const bool grey = image.channels < 3;
    for (std::size_t p = 0; p < out.values.size(); ++p) {
        const float* px = &image.pixels[p * image.channels];
        if (grey) {
            out.values[p] = std::uint8_t(quantize8(px[0]));
        } else {
            // 1000 Y = 299 R + 587 G + 114 B, rounded half up: at most 255 for codes ≤ 255.
            const int y1000 =
                299 * quantize8(px[0]) + 587 * quantize8(px[1]) + 114 * quantize8(px[2]);
            out.values[p] = std::uint8_t((y1000 + 500) / 1000);
        }
    }
    return out;
}

}  // namespace odibr
