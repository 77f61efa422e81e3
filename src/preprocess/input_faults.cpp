#include "odibr/input_faults.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "odibr/depth_codec.h"
#include "odibr/error.h"
#include "odibr/image.h"
#include "synth/hash.h"

namespace odibr {

namespace {

// A standard normal number for one pixel and channel of one view, from a hash (Box-Muller), so
// that the noise does not depend on the order the pixels are visited in.
double normalAt(const InputFaults& f, std::size_t frame, std::size_t index, std::size_t pixel,
                std::uint64_t channel) {
    const std::uint64_t h = synth::mix(synth::mix(f.seed, frame, index), pixel, channel);
    const double u1 = std::max(synth::unitInterval(h), 1e-300);
    const double u2 = synth::unitInterval(synth::mix(h));
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
}

// Gaussian blur of inverse depth over the pixels with depth, one axis: each valid pixel takes
// the weighted mean of the valid pixels within 3σ along the axis.
void blurInverseDepth(std::vector<double>& inverse, std::vector<double>& weight, int w, int h,
                      double sigma, bool along_x) {
    const int radius = int(std::ceil(3 * sigma));
    std::vector<double> kernel(std::size_t(2 * radius + 1));
    for (int i = -radius; i <= radius; ++i) {
        kernel[std::size_t(i + radius)] = std::exp(-0.5 * i * i / (sigma * sigma));
    }
    const std::vector<double> in_value = inverse, in_weight = weight;
    const int lines = along_x ? h : w, length = along_x ? w : h;
    tbb::parallel_for(0, lines, [&](int line) {
        for (int i = 0; i < length; ++i) {
            double value = 0, total = 0;
            for (int k = std::max(0, i - radius); k <= std::min(length - 1, i + radius); ++k) {
                const std::size_t q =
                    along_x ? std::size_t(line) * w + k : std::size_t(k) * w + line;
                const double c = kernel[std::size_t(k - i + radius)] * in_weight[q];
                value += c * in_value[q];
                total += c;
            }
            const std::size_t p = along_x ? std::size_t(line) * w + i : std::size_t(i) * w + line;
            inverse[p] = total > 0 ? value / total : 0;
            weight[p] = total > 0 ? 1.0 : 0.0;
        }
    });
}

void softenEdges(Image& depth, double sigma) {
    const int w = depth.width, h = depth.height;
    std::vector<double> inverse(depth.pixels.size()), weight(depth.pixels.size());
    for (std::size_t p = 0; p < depth.pixels.size(); ++p) {
        const bool valid = isValidDepth(depth.pixels[p]);
        inverse[p] = valid ? 1.0 / depth.pixels[p] : 0;
        weight[p] = valid ? 1.0 : 0.0;
    }
    blurInverseDepth(inverse, weight, w, h, sigma, true);
    blurInverseDepth(inverse, weight, w, h, sigma, false);
    for (std::size_t p = 0; p < depth.pixels.size(); ++p) {
        if (isValidDepth(depth.pixels[p]) && inverse[p] > 0)
            depth.pixels[p] = float(1 / inverse[p]);
    }
}

// The depth one pixel to the right: pixel x takes what pixel x − 1 had (the first column keeps
// its own), as where the depth map is registered a pixel off against the colour.
void shiftRight(Image& depth) {
    for (int y = 0; y < depth.height; ++y) {
        for (int x = depth.width - 1; x > 0; --x) depth.at(x, y) = depth.at(x - 1, y);
    }
}

void require(bool ok, const std::string& field, const std::string& value,
             const std::string& reason) {
    if (!ok) throw Error("", field, value, reason);
}

}  // namespace

void validate(const InputFaults& f) {
    require(f.depth_blur_px >= 0 && f.depth_blur_px <= 64, "depth_blur_px",
            std::to_string(f.depth_blur_px), "expected 0 (none) to 64 pixels");
    require(f.depth_noise >= 0 && f.depth_noise < 1, "depth_noise", std::to_string(f.depth_noise),
            "expected a relative standard deviation in [0, 1)");
    require(f.color_noise >= 0 && f.color_noise <= 1, "color_noise", std::to_string(f.color_noise),
            "expected a fraction of full scale in [0, 1]");
    require(f.depth_levels == 0 || (f.depth_levels >= 2 && f.depth_levels <= 65536), "depth_levels",
            std::to_string(f.depth_levels), "expected 0 (none) or 2 to 65536 levels");
    require(f.depth_shift_every >= 0, "depth_shift_every", std::to_string(f.depth_shift_every),
            "expected 0 (none) or a camera count");
}

void applyInputFaults(View& view, std::size_t index, std::size_t frame, const InputFaults& f) {
    Image& depth = view.depth;
    if (f.depth_blur_px > 0) softenEdges(depth, f.depth_blur_px);
    if (f.depth_shift_every > 0 && (index + 1) % std::size_t(f.depth_shift_every) == 0) {
        shiftRight(depth);
    }
    const Camera& cam = view.camera();
    const bool ranged = cam.depth_near > 0 && cam.depth_far > cam.depth_near;
    for (std::size_t p = 0; p < depth.pixels.size(); ++p) {
        float& z = depth.pixels[p];
        if (!isValidDepth(z)) continue;
        if (f.depth_noise > 0) z *= float(1 + f.depth_noise * normalAt(f, frame, index, p, 0));
        if (f.depth_levels > 0 && ranged) {
            const double inv_near = 1 / cam.depth_near, inv_far = 1 / cam.depth_far;
            const double t = std::clamp((1 / double(z) - inv_far) / (inv_near - inv_far), 0.0, 1.0);
            const double level = std::round(t * (f.depth_levels - 1)) / (f.depth_levels - 1);
            z = float(1 / (level * (inv_near - inv_far) + inv_far));
        }
    }
    if (f.color_noise > 0) {
        for (std::size_t i = 0; i < view.color.pixels.size(); ++i) {
            const double encoded = linearToSrgb(view.color.pixels[i]) +
                                   f.color_noise * normalAt(f, frame, index, i / 3, 1 + i % 3);
            view.color.pixels[i] = srgbToLinear(float(std::clamp(encoded, 0.0, 1.0)));
        }
    }
}

std::string inputFaultsJson(const InputFaults& f) {
    const nlohmann::json j = {
        {"depth_blur_px", f.depth_blur_px}, {"depth_noise", f.depth_noise},
        {"depth_levels", f.depth_levels},   {"depth_shift_every", f.depth_shift_every},
        {"color_noise", f.color_noise},     {"seed", f.seed}};
    return j.dump(1) + "\n";
}

}  // namespace odibr
