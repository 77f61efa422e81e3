#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "odibr/error.h"
#include "odibr/inpaint.h"

namespace odibr {

std::optional<Inpaint> inpaintFromName(const std::string& name) {
    if (name == "none") return Inpaint::None;
    if (name == "depth") return Inpaint::Depth;
    return std::nullopt;
}

const char* inpaintName(Inpaint inpaint) {
    return inpaint == Inpaint::Depth ? "depth" : "none";
}

namespace {

// One level of the pyramid: colour and depth where `weight` > 0. The weight is the share of
// the sample's footprint that known background pixels cover, so that a block holding a few
// background pixels beside the foreground counts for little against a full one.
struct Level {
    int width = 0, height = 0;
    std::vector<float> rgb, depth, weight;

    Level(int w, int h)
        : width(w),
          height(h),
          rgb(std::size_t(w) * h * 3),
          depth(std::size_t(w) * h),
          weight(std::size_t(w) * h) {}
    [[nodiscard]] std::size_t at(int x, int y) const { return std::size_t(y) * width + x; }
};

struct Candidate {
    std::size_t index;
    float share;  // the sample's share of the footprint (box or bilinear)
};

// The weighted mean of the candidates of `level` whose depth lies within the tolerance of the
// farthest one, into pixel `out` of `dest`; false when no candidate has a sample.
bool farthestMean(const Level& level, const Candidate* candidates, int count, float tolerance,
                  Level& dest, std::size_t out) {
    float farthest = 0;
    double shares = 0;
    for (int k = 0; k < count; ++k) {
        shares += candidates[k].share;
        if (level.weight[candidates[k].index] > 0) {
            farthest = std::max(farthest, level.depth[candidates[k].index]);
        }
    }
    if (!(farthest > 0)) return false;
    double sum[4] = {0, 0, 0, 0}, total = 0;
    for (int k = 0; k < count; ++k) {
        const std::size_t i = candidates[k].index;
        if (!(level.weight[i] > 0) || level.depth[i] * (1 + tolerance) < farthest) continue;
        const double w = double(candidates[k].share) * level.weight[i];
        for (int c = 0; c < 3; ++c) sum[c] += w * level.rgb[3 * i + c];
        sum[3] += w * level.depth[i];
        total += w;
    }
    for (int c = 0; c < 3; ++c) dest.rgb[3 * out + c] = float(sum[c] / total);
    dest.depth[out] = float(sum[3] / total);
    dest.weight[out] = float(total / shares);
    return true;
}

// Push: each coarser sample averages its 2 × 2 finer samples, the background ones only.
Level push(const Level& fine, float tolerance) {
    Level coarse((fine.width + 1) / 2, (fine.height + 1) / 2);
    tbb::parallel_for(0, coarse.height, [&](int y) {
        for (int x = 0; x < coarse.width; ++x) {
            Candidate children[4];
            int count = 0;
            for (int j = 0; j < 2; ++j) {
                for (int i = 0; i < 2; ++i) {
                    const int fx = 2 * x + i, fy = 2 * y + j;
                    if (fx >= fine.width || fy >= fine.height) continue;
                    const std::size_t f = fine.at(fx, fy);
                    children[count++] = {f, 1.0f};
                }
            }
            (void)farthestMean(fine, children, count, tolerance, coarse, coarse.at(x, y));
        }
    });
    return coarse;
}

// Pull: every empty sample of `fine` takes the bilinear mean of the background ones among its
// four nearest samples of the complete level above.
void pull(const Level& coarse, float tolerance, Level& fine) {
    const auto taps = [](int x, int size, int* at, float* share) {
        const double u = (x + 0.5) / 2 - 0.5;
        const int x0 = int(std::floor(u));
        const float t = float(u - x0);
        at[0] = std::clamp(x0, 0, size - 1);
        at[1] = std::clamp(x0 + 1, 0, size - 1);
        share[0] = 1 - t;
        share[1] = t;
    };
    tbb::parallel_for(0, fine.height, [&](int y) {
        int ys[2];
        float wy[2];
        taps(y, coarse.height, ys, wy);
        for (int x = 0; x < fine.width; ++x) {
            const std::size_t f = fine.at(x, y);
            if (fine.weight[f] > 0) continue;
            int xs[2];
            float wx[2];
            taps(x, coarse.width, xs, wx);
            const Candidate parents[4] = {{coarse.at(xs[0], ys[0]), wx[0] * wy[0]},
                                          {coarse.at(xs[1], ys[0]), wx[1] * wy[0]},
                                          {coarse.at(xs[0], ys[1]), wx[0] * wy[1]},
                                          {coarse.at(xs[1], ys[1]), wx[1] * wy[1]}};
            (void)farthestMean(coarse, parents, 4, tolerance, fine, f);
        }
    });
}

}  // namespace

std::size_t fillHoles(Film& film, const InpaintSettings& settings) {
    const int width = film.width(), height = film.height();
    Level base(width, height);
    std::size_t holes = 0;
    for (std::size_t p = 0; p < base.weight.size(); ++p) {
        const float z = film.depth.pixels[p];
        holes += film.holes[p] != 0;
        if (film.holes[p] || !(z > 0) || !std::isfinite(z)) continue;
        std::copy_n(&film.rgb.pixels[3 * p], 3, &base.rgb[3 * p]);
        base.depth[p] = z;
        base.weight[p] = 1;
    }
    if (holes == 0) return 0;
    std::vector<Level> pyramid;
    pyramid.push_back(std::move(base));
    while (pyramid.back().width > 1 || pyramid.back().height > 1) {
        Level coarser = push(pyramid.back(), settings.depth_tolerance);
        pyramid.push_back(std::move(coarser));
    }
    if (!(pyramid.back().weight[0] > 0)) return 0;  // nothing to fill from
    for (std::size_t l = pyramid.size() - 1; l > 0; --l) {
        pull(pyramid[l], settings.depth_tolerance, pyramid[l - 1]);
    }
    const Level& filled = pyramid.front();
    for (std::size_t p = 0; p < filled.weight.size(); ++p) {
        if (!film.holes[p]) continue;
        std::copy_n(&filled.rgb[3 * p], 3, &film.rgb.pixels[3 * p]);
        film.depth.pixels[p] = filled.depth[p];
    }
    return holes;
}

}  // namespace odibr
