#include "view_dependent/flag_region.h"

#include <algorithm>
#include <cmath>
#include <deque>

#include "odibr/blend.h"
#include "odibr/depth_codec.h"

namespace odibr::vd {
namespace {

constexpr int kOutlierRadius = 5;  // pixels (at 256 wide) of the local median of seeds' depths
constexpr int kMedianRadius = 2;   // of the parallax depth's median filter

// The pixel grid of one camera, with 4- and 8-neighbour walks.
struct Grid {
    int w, h;
    [[nodiscard]] std::size_t at(int x, int y) const { return std::size_t(y) * w + x; }
    [[nodiscard]] bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < w && y < h; }
};

float medianOf(std::vector<float>& values) {
    const auto mid = values.begin() + values.size() / 2;
    std::nth_element(values.begin(), mid, values.end());
    return *mid;
}

// Seeds whose parallax depth is far from the median of the seeds around them go.
void dropOutliers(const Grid& g, std::vector<std::uint8_t>& seed, const std::vector<float>& depth,
                  int radius, float max_outlier) {
    std::vector<std::uint8_t> keep = seed;
    std::vector<float> around;
    for (int y = 0; y < g.h; ++y) {
        for (int x = 0; x < g.w; ++x) {
            if (!seed[g.at(x, y)]) continue;
            around.clear();
            for (int v = std::max(0, y - radius); v <= std::min(g.h - 1, y + radius); ++v) {
                for (int u = std::max(0, x - radius); u <= std::min(g.w - 1, x + radius); ++u) {
                    if (seed[g.at(u, v)]) around.push_back(depth[g.at(u, v)]);
                }
            }
            const float median = medianOf(around);
            if (std::abs(depth[g.at(x, y)] - median) > max_outlier * median) keep[g.at(x, y)] = 0;
        }
    }
    seed = keep;
}

// 8-connected regions of seeds smaller than min_size go.
void dropSpecks(const Grid& g, std::vector<std::uint8_t>& seed, std::size_t min_size) {
    std::vector<int> label(seed.size(), -1);
    std::vector<std::size_t> members;
    for (std::size_t start = 0; start < seed.size(); ++start) {
        if (!seed[start] || label[start] >= 0) continue;
        members.assign(1, start);
        label[start] = 1;
        for (std::size_t i = 0; i < members.size(); ++i) {
            const int x = int(members[i] % g.w), y = int(members[i] / g.w);
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dx = -1; dx <= 1; ++dx) {
                    if (!g.inside(x + dx, y + dy)) continue;
                    const std::size_t q = g.at(x + dx, y + dy);
                    if (seed[q] && label[q] < 0) label[q] = 1, members.push_back(q);
                }
            }
        }
        if (members.size() < min_size) {
            for (std::size_t q : members) seed[q] = 0;
        }
    }
}

// Unflagged regions that the flag encloses on the same surface (a reflection too flat to
// judge, in the middle of a mirror) are flagged too, with the parallax depth of the nearest
// flagged pixel, unless a pixel there is clearly Lambertian. A region that touches the image's
// border, another surface or a pixel without depth stays as it is.
template <typename IsLambertian>
void fillEnclosedHoles(const Grid& g, std::vector<std::uint8_t>& flag, std::vector<float>& parallax,
                       const Image& depth, IsLambertian&& lambertian) {
    std::vector<std::uint8_t> visited(flag.size(), 0);
    std::vector<std::size_t> members;
    const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
    for (std::size_t start = 0; start < flag.size(); ++start) {
        if (flag[start] || visited[start]) continue;
        members.assign(1, start);
        visited[start] = 1;
        bool enclosed = true;
        for (std::size_t i = 0; i < members.size(); ++i) {
            const std::size_t p = members[i];
            const int x = int(p % g.w), y = int(p / g.w);
            if (!isValidDepth(depth.pixels[p]) || lambertian(p)) enclosed = false;
            for (int k = 0; k < 4; ++k) {
                if (!g.inside(x + dx[k], y + dy[k])) {
                    enclosed = false;
                    continue;
                }
                const std::size_t q = g.at(x + dx[k], y + dy[k]);
                if (!isValidDepth(depth.pixels[q]) ||
                    !sameSurface(depth.pixels[p], depth.pixels[q], kSameSurfaceThreshold)) {
                    enclosed = false;
                }
                if (!flag[q] && !visited[q]) {
                    visited[q] = 1;
                    members.push_back(q);
                }
            }
        }
        if (!enclosed) continue;
        // Inwards from the flagged ring, each pixel taking a flagged neighbour's depth.
        std::deque<std::size_t> queue;
        for (std::size_t p : members) {
            const int x = int(p % g.w), y = int(p / g.w);
            for (int k = 0; k < 4; ++k) {
                const std::size_t q = g.at(x + dx[k], y + dy[k]);
                if (flag[q]) {
                    parallax[p] = parallax[q];
                    flag[p] = 2;  // reached
                    queue.push_back(p);
                    break;
                }
            }
        }
        while (!queue.empty()) {
            const std::size_t p = queue.front();
            queue.pop_front();
            const int x = int(p % g.w), y = int(p / g.w);
            for (int k = 0; k < 4; ++k) {
                const std::size_t q = g.at(x + dx[k], y + dy[k]);
                if (flag[q]) continue;
                parallax[q] = parallax[p];
                flag[q] = 2;
                queue.push_back(q);
            }
        }
        for (std::size_t p : members) flag[p] = 1;
    }
}

}  // namespace

ParallaxLayer flagRegion(const SweepEvidence& ev, const Image& depth,
                         const AnalysisSettings& settings) {
    const Grid g{ev.width, ev.height};
    const std::size_t n = std::size_t(g.w) * g.h;
    const double scale = g.w / 256.0;
    const auto scaled = [&](double px) {
        return px > 0 ? std::max(1, int(std::lround(px * scale))) : 0;
    };

    std::vector<std::uint8_t> flag(n, 0);
    for (std::size_t p = 0; p < n; ++p) flag[p] = isSeed(ev, p, depth.pixels[p], settings);
    dropOutliers(g, flag, ev.best_depth, scaled(kOutlierRadius), float(settings.max_outlier));
    dropSpecks(g, flag, std::size_t(std::lround(settings.min_region_px * scale * scale)));
    const std::vector<std::uint8_t> seed = flag;

    // Growth, breadth first from every seed at once: into pixels on the same surface as the
    // pixel grown from that are not clearly Lambertian (textured, photo-consistent at their own
    // depth), taking its parallax depth.
    std::vector<float> parallax(n, 0.0f);
    std::vector<int> distance(n, -1);
    std::deque<std::size_t> queue;
    for (std::size_t p = 0; p < n; ++p) {
        if (!flag[p]) continue;
        parallax[p] = ev.best_depth[p];
        distance[p] = 0;
        queue.push_back(p);
    }
    const auto lambertian = [&](std::size_t p) {
        return ev.texture[p] >= float(settings.min_texture) && ev.own_cost[p] < kNotJudged &&
               ev.own_cost[p] < float(settings.max_best_cost) &&
               ev.own_cost[p] - ev.best_cost[p] < 0.5f * float(settings.min_cost_gain);
    };
    const int grow = scaled(settings.grow_px);
    while (!queue.empty()) {
        const std::size_t p = queue.front();
        queue.pop_front();
        if (distance[p] >= grow) continue;
        const int x = int(p % g.w), y = int(p / g.w);
        const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
        for (int i = 0; i < 4; ++i) {
            if (!g.inside(x + dx[i], y + dy[i])) continue;
            const std::size_t q = g.at(x + dx[i], y + dy[i]);
            const float z = depth.pixels[q];
            if (distance[q] >= 0 || !isValidDepth(z) ||
                !sameSurface(z, depth.pixels[p], kSameSurfaceThreshold) || lambertian(q))
                continue;
            distance[q] = distance[p] + 1;
            flag[q] = 1;
            // A pixel's own sweep, where it found a good match, knows its depth better.
            const bool matched = ev.best_cost[q] < float(settings.max_best_cost) &&
                                 ev.best_depth[q] > depth.pixels[q];
            parallax[q] = matched ? ev.best_depth[q] : parallax[p];
            queue.push_back(q);
        }
    }

    fillEnclosedHoles(g, flag, parallax, depth, lambertian);

    ParallaxLayer layer;
    layer.flag = Image(g.w, g.h, 1);
    layer.depth = Image(g.w, g.h, 1);
    layer.confidence = Image(g.w, g.h, 2);
    // Median of the flagged pixels' parallax depths around each, never in front of the surface.
    std::vector<float> around;
    const int r = kMedianRadius;
    for (int y = 0; y < g.h; ++y) {
        for (int x = 0; x < g.w; ++x) {
            const std::size_t p = g.at(x, y);
            if (!flag[p]) continue;
            around.clear();
            for (int v = std::max(0, y - r); v <= std::min(g.h - 1, y + r); ++v) {
                for (int u = std::max(0, x - r); u <= std::min(g.w - 1, x + r); ++u) {
                    if (flag[g.at(u, v)]) around.push_back(parallax[g.at(u, v)]);
                }
            }
            layer.depth.pixels[p] = std::max(medianOf(around), depth.pixels[p]);
        }
    }
    // The border pulled in: a flagged pixel within `shrink` of an unflagged pixel that has
    // depth (another surface or a frame; the image's border does not count) is dropped, and a
    // grown one, which no test of its own confirmed, one pixel further.
    for (int y = 0; y < g.h; ++y) {
        for (int x = 0; x < g.w; ++x) {
            const std::size_t p = g.at(x, y);
            if (!flag[p]) continue;
            const int shrink = scaled(settings.shrink_px) + (seed[p] ? 0 : 1);
            bool border = false;
            for (int v = std::max(0, y - shrink); v <= std::min(g.h - 1, y + shrink) && !border;
                 ++v) {
                for (int u = std::max(0, x - shrink); u <= std::min(g.w - 1, x + shrink); ++u) {
                    const std::size_t q = g.at(u, v);
                    if (!flag[q] && isValidDepth(depth.pixels[q])) {
                        border = true;
                        break;
                    }
                }
            }
            if (border) {
                layer.depth.pixels[p] = 0;
                continue;
            }
            layer.flag.pixels[p] = 1;
            const float gain = ev.own_cost[p] < kNotJudged && ev.best_cost[p] < kNotJudged
                                   ? ev.own_cost[p] - ev.best_cost[p]
                                   : 0.0f;
            const float margin = std::clamp(gain / (2 * float(settings.min_cost_gain)), 0.0f, 1.0f);
            const float match =
                std::clamp(1.0f - ev.best_cost[p] / float(settings.max_best_cost), 0.0f, 1.0f);
            layer.confidence.at(x, y, 0) = seed[p] ? margin : 0.5f * margin;
            layer.confidence.at(x, y, 1) = seed[p] ? match : 0.0f;
        }
    }
    return layer;
}

}  // namespace odibr::vd
