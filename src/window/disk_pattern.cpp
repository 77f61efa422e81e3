#include "odibr/disk_pattern.h"

#include <tbb/parallel_for.h>

#include <cmath>

#include "odibr/lightfield.h"

namespace odibr {

std::vector<int> dominantCameras(const Camera& view, const std::vector<Camera>& inputs,
                                 const DiskWindow& window) {
    // Rebased to the rig centre, as the renderers compute the same weights.
    const Vec3d origin = rigCentre(inputs);
    const Vec3d O = view.C - origin;
    std::vector<Vec3d> centres, axes;
    for (const Camera& c : inputs) {
        centres.push_back(c.C - origin);
        axes.push_back(c.windowAxis());
    }
    std::vector<int> dominant(std::size_t(view.width) * view.height, -1);
    tbb::parallel_for(0, view.height, [&](int y) {
        for (int x = 0; x < view.width; ++x) {
            const Vec3d d = view.rayDirection({x + 0.5, y + 0.5});
            double best = 0;
            int& winner = dominant[std::size_t(y) * view.width + x];
            for (int i = 0; i < int(inputs.size()); ++i) {
                const double w = window.weight(O, d, centres[i], axes[i]);
                if (w > best) {
                    best = w;
                    winner = i;
                }
            }
        }
    });
    return dominant;
}

Vec3f patternColour(int camera) {
    // Hues a golden angle apart never repeat and neighbouring indices stay far apart; three
    // saturation/value tiers separate indices whose hues come close.
    const double hue = std::fmod(camera * 0.6180339887498949, 1.0) * 6.0;
    const int tier = camera % 3;
    const float s = tier == 1 ? 0.55f : 0.85f, v = tier == 2 ? 0.7f : 1.0f;
    const int sector = int(hue) % 6;
    const float f = float(hue - std::floor(hue));
    const float p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
    switch (sector) {
        case 0:
            return {v, t, p};
        case 1:
            return {q, v, p};
        case 2:
            return {p, v, t};
        case 3:
            return {p, q, v};
        case 4:
            return {t, p, v};
        default:
            return {v, p, q};
    }
}

Image diskPattern(const Camera& view, const std::vector<Camera>& inputs, const DiskWindow& window) {
    const std::vector<int> dominant = dominantCameras(view, inputs, window);
    Image image(view.width, view.height, 3);
    for (std::size_t p = 0; p < dominant.size(); ++p) {
        if (dominant[p] < 0) continue;
        const Vec3f c = patternColour(dominant[p]);
        for (int k = 0; k < 3; ++k) image.pixels[3 * p + k] = c[k];
    }
    return image;
}

}  // namespace odibr
