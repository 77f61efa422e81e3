#include "rod_coverage.h"

#include <algorithm>
#include <cstdint>
#include <set>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace odibr::test {

namespace {

using Mask = std::vector<std::uint8_t>;

constexpr int kGrid = 4;  // rays per pixel and axis: a 0.5 px rod meets at least two columns

// Per rod, the pixels where some ray of the grid first meets it.
std::vector<Mask> pixelsSeen(const SynthScene& scene, const Camera& view,
                             const std::vector<const SynthObject*>& rods) {
    std::vector<Mask> seen(rods.size(), Mask(std::size_t(view.width) * view.height, 0));
    tbb::parallel_for(tbb::blocked_range<int>(0, view.height), [&](const auto& rows) {
        for (int row = rows.begin(); row != rows.end(); ++row) {
            for (int col = 0; col < view.width; ++col) {
                for (int k = 0; k < kGrid * kGrid; ++k) {
                    const Vec2d px(col + (k % kGrid + 0.5) / kGrid,
                                   row + (k / kGrid + 0.5) / kGrid);
                    const auto hit = scene.intersect(view.C, view.rayDirection(px));
                    if (!hit) continue;
                    const auto rod = std::find(rods.begin(), rods.end(), hit->object);
                    if (rod == rods.end()) continue;
                    seen[rod - rods.begin()][std::size_t(row) * view.width + col] = 1;
                }
            }
        }
    });
    return seen;
}

// The pixels within 1 px (8-neighbourhood) of the mask's.
Mask grown(const Mask& mask, int width, int height) {
    Mask out(mask.size(), 0);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            if (!mask[std::size_t(y) * width + x]) continue;
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dx = -1; dx <= 1; ++dx) {
                    const int nx = x + dx, ny = y + dy;
                    if (nx >= 0 && ny >= 0 && nx < width && ny < height) {
                        out[std::size_t(ny) * width + nx] = 1;
                    }
                }
            }
        }
    }
    return out;
}

double alpha(const Image& color, const Image& background, std::size_t p, const Vec3d& rod) {
    const Vec3d i(color.pixels[3 * p], color.pixels[3 * p + 1], color.pixels[3 * p + 2]);
    const Vec3d b(background.pixels[3 * p], background.pixels[3 * p + 1],
                  background.pixels[3 * p + 2]);
    const Vec3d contrast = rod - b;
    return std::clamp((i - b).dot(contrast) / contrast.squaredNorm(), 0.0, 1.0);
}

}  // namespace

std::vector<RodCoverage> rodCoverage(const SynthScene& scene, const Camera& view, int samples,
                                     const Image& truth_color, const Image& rendered_color,
                                     const std::string& prefix) {
    // The colour solve needs each rod's shade to be its albedo everywhere.
    if (scene.ambient != 1) throw std::invalid_argument("rodCoverage needs ambient 1");
    SynthScene background = scene;
    background.objects.clear();
    std::vector<const SynthObject*> rods;
    for (const SynthObject& object : scene.objects) {
        if (object.name.rfind(prefix, 0) != 0) {
            background.objects.push_back(object);
        } else if (object.material.texture.pattern != Texture::Pattern::Constant) {
            throw std::invalid_argument("rodCoverage needs rods of one colour: " + object.name);
        } else {
            rods.push_back(&object);
        }
    }
    Image b, depth;
    renderView(background, view, samples, b, depth);

    const int w = view.width, h = view.height;
    const std::vector<Mask> seen = pixelsSeen(scene, view, rods);
    std::vector<Mask> near;
    std::vector<int> rods_near(std::size_t(w) * h, 0);
    for (const Mask& s : seen) {
        near.push_back(grown(s, w, h));
        for (std::size_t p = 0; p < rods_near.size(); ++p) rods_near[p] += near.back()[p];
    }

    std::vector<RodCoverage> out;
    for (std::size_t r = 0; r < rods.size(); ++r) {
        RodCoverage c;
        c.name = rods[r]->name;
        const Vec3d colour = rods[r]->material.texture.a;
        std::set<int> rows, cols;
        for (std::size_t p = 0; p < rods_near.size(); ++p) {
            if (!near[r][p] || rods_near[p] != 1) continue;
            ++c.pixels;
            c.truth += alpha(truth_color, b, p, colour);
            c.rendered += alpha(rendered_color, b, p, colour);
            if (seen[r][p]) rows.insert(int(p) / w), cols.insert(int(p) % w);
        }
        c.length_px = int(std::max(rows.size(), cols.size()));
        if (c.pixels > 0) out.push_back(c);
    }
    return out;
}

}  // namespace odibr::test
