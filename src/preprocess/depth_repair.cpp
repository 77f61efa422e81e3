#include "odibr/depth_repair.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "odibr/blend.h"
#include "odibr/depth_codec.h"
#include "odibr/image.h"
#include "view_dependent/photo_consistency.h"

namespace odibr {

namespace {

constexpr int kRun = 5;  // the length of the runs tested for linearity
// Under Auto, fewer steps than this tell nothing about a camera's edges.
constexpr std::size_t kMinSteps = 64;
// A step's side is straight when its three pixels bend by at most this share of the step (a
// blur of σ 1 px bends the side beside the step by ≈ 45 % of it, σ 1.5 by ≈ 35 %).
constexpr float kStraightSide = 0.1f;
// A thin object's true inverse depth may lie up to this many times the rise of its blurred
// peak above the background (a 3-pixel line under a blur of σ 1.5 keeps 38 % of it)...
constexpr float kThinReach = 3.0f;
constexpr int kSweepSteps = 96;
// ... and up to this many times where no reliable pixel of the neighbourhood lies on the surface
// of its nearest pixel, a peak of a line too thin to have reliable pixels of its own (a 1-pixel
// line keeps 1 / (√(2π) σ) of its rise: 27 % under σ 1.5, 20 % under σ 2). The sweep takes
// proportionally more steps there, at the same spacing.
constexpr float kPeakReach = 5.0f;
constexpr int kPeakSweepSteps = int(kSweepSteps * kPeakReach / kThinReach);
constexpr float kPlateau = 0.01f;
// The distance (pixels) at which a reliable neighbour's weight falls to e^-1/2: the nearest of a
// side speak for it, the farther only where there are none nearer.
constexpr float kSpatialSigma = 2.0f;
constexpr int kSmoothRadius = 3;
// Above this relative noise, runs are tested for linearity on the 3 × 3 mean.
constexpr double kSmoothedNoise = 0.0025;
// The least departure from linear that counts: a blurred step's tail bends its runs by less
// than 1 % a few pixels out, where its depth is still 2 % off.
constexpr double kMinTolerance = 0.003;
// The colour-guided side wins unless a swept depth agrees better by this much; a swept depth
// whose cost is above kMaxCost (mean sRGB distance) is no better evidence than the side.
constexpr float kSideMargin = 0.02f, kMaxCost = 0.15f;

// Inverse depth per pixel, 0 where there is no depth.
std::vector<float> inverseDepthOf(const Image& depth) {
    std::vector<float> inverse(depth.pixels.size());
    for (std::size_t p = 0; p < inverse.size(); ++p) {
        inverse[p] = isValidDepth(depth.pixels[p]) ? 1.0f / depth.pixels[p] : 0.0f;
    }
    return inverse;
}

// The largest distance of five samples at x = −2 … 2 from their least-squares line.
float lineResidual(const std::array<float, kRun>& v) {
    const float mean = (v[0] + v[1] + v[2] + v[3] + v[4]) / 5;
    const float slope = (2 * (v[4] - v[0]) + (v[3] - v[1])) / 10;
    float worst = 0;
    for (int i = 0; i < kRun; ++i) {
        worst = std::max(worst, std::abs(v[std::size_t(i)] - mean - slope * float(i - 2)));
    }
    return worst;
}

// The smallest relative line residual of the 5-pixel runs through (x, y) along one axis that
// have depth throughout; infinity where there is none.
float bestRunResidual(const std::vector<float>& inverse, int w, int h, int x, int y, int dx,
                      int dy) {
    const float own = inverse[std::size_t(y) * w + x];
    float best = std::numeric_limits<float>::infinity();
    for (int offset = 0; offset < kRun; ++offset) {
        const int x0 = x - offset * dx, y0 = y - offset * dy;
        const int x1 = x0 + (kRun - 1) * dx, y1 = y0 + (kRun - 1) * dy;
        if (x0 < 0 || y0 < 0 || x1 >= w || y1 >= h) continue;
        std::array<float, kRun> run{};
        bool complete = true;
        for (int i = 0; i < kRun && complete; ++i) {
            run[std::size_t(i)] = inverse[std::size_t(y0 + i * dy) * w + (x0 + i * dx)];
            complete = run[std::size_t(i)] > 0;
        }
        if (complete) best = std::min(best, lineResidual(run) / own);
    }
    return best;
}

// Per pixel, the least and greatest inverse depth of its (2r+1)² neighbourhood (infinity and 0
// where it holds no depth); separable running minimum and maximum.
struct WindowRange {
    std::vector<float> lo, hi;

    // Whether the neighbourhood spans more than `threshold` of its largest: a depth edge's zone.
    [[nodiscard]] bool spans(std::size_t p, float threshold) const {
        return hi[p] > 0 && hi[p] - lo[p] > threshold * hi[p];
    }
};

WindowRange windowRange(const std::vector<float>& inverse, int w, int h, int r) {
    const float kInf = std::numeric_limits<float>::infinity();
    std::vector<float> lo(inverse.size()), hi(inverse.size());
    tbb::parallel_for(0, h, [&](int y) {
        for (int x = 0; x < w; ++x) {
            float a = kInf, b = 0;
            for (int k = std::max(0, x - r); k <= std::min(w - 1, x + r); ++k) {
                const float v = inverse[std::size_t(y) * w + k];
                if (v > 0) a = std::min(a, v), b = std::max(b, v);
            }
            lo[std::size_t(y) * w + x] = a, hi[std::size_t(y) * w + x] = b;
        }
    });
    WindowRange range{std::vector<float>(inverse.size()), std::vector<float>(inverse.size())};
    tbb::parallel_for(0, h, [&](int y) {
        for (int x = 0; x < w; ++x) {
            float a = kInf, b = 0;
            for (int k = std::max(0, y - r); k <= std::min(h - 1, y + r); ++k) {
                a = std::min(a, lo[std::size_t(k) * w + x]);
                b = std::max(b, hi[std::size_t(k) * w + x]);
            }
            range.lo[std::size_t(y) * w + x] = a, range.hi[std::size_t(y) * w + x] = b;
        }
    });
    return range;
}

// The relative noise of inverse depth away from edges: the robust spread of each pixel's
// distance from the mean of its centred 5-pixel runs (for independent noise of deviation σ that
// distance has deviation √0.8 σ).
double estimateNoise(const std::vector<float>& inverse, const WindowRange& window, float threshold,
                     int w, int h) {
    std::vector<float> residuals;
    for (int y = 2; y + 2 < h; y += 2) {
        for (int x = 2; x + 2 < w; x += 2) {
            const std::size_t p = std::size_t(y) * w + x;
            if (window.spans(p, threshold) || inverse[p] <= 0) continue;
            for (const auto [dx, dy] : {std::array<int, 2>{1, 0}, std::array<int, 2>{0, 1}}) {
                float sum = 0;
                bool complete = true;
                for (int i = -2; i <= 2 && complete; ++i) {
                    const float v = inverse[std::size_t(y + i * dy) * w + (x + i * dx)];
                    sum += v;
                    complete = v > 0;
                }
                if (complete) residuals.push_back(std::abs(inverse[p] - sum / 5) / inverse[p]);
            }
        }
    }
    if (residuals.empty()) return 0;
    const auto middle = residuals.begin() + long(residuals.size() / 2);
    std::nth_element(residuals.begin(), middle, residuals.end());
    return 1.4826 * double(*middle) / std::sqrt(0.8);
}

// Between two RGB colours.
float squaredDistance(const float* a, const float* b) {
    return (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
           (a[2] - b[2]) * (a[2] - b[2]);
}

// The inverse depth of the reliable neighbours within the search radius whose colour is the
// pixel's (a colour- and distance-weighted median); 0 where no neighbour's colour is close
// enough.
float sideOf(const std::vector<float>& inverse, const std::vector<std::uint8_t>& ramp,
             const std::vector<float>& encoded, int w, int h, int x, int y,
             const DepthRepairSettings& s, std::vector<std::array<float, 2>>& candidates) {
    const float* own = &encoded[3 * (std::size_t(y) * w + x)];
    const float colour_scale = -0.5f / (s.color_sigma * s.color_sigma);
    const float spatial_scale = -0.5f / (kSpatialSigma * kSpatialSigma);
    candidates.clear();
    float best_colour = 0, total = 0;
    for (int qy = std::max(0, y - s.search_radius); qy <= std::min(h - 1, y + s.search_radius);
         ++qy) {
        for (int qx = std::max(0, x - s.search_radius); qx <= std::min(w - 1, x + s.search_radius);
             ++qx) {
            const std::size_t q = std::size_t(qy) * w + qx;
            if (ramp[q] || inverse[q] <= 0) continue;
            const float* c = &encoded[3 * q];
            const float dc = squaredDistance(c, own);
            const float colour = std::exp(colour_scale * dc);
            const float d2 = float((qx - x) * (qx - x) + (qy - y) * (qy - y));
            const float weight = colour * std::exp(spatial_scale * d2);
            best_colour = std::max(best_colour, colour);
            candidates.push_back({inverse[q], weight});
            total += weight;
        }
    }
    if (best_colour < s.min_color_weight || total <= 0) return 0;
    std::sort(candidates.begin(), candidates.end(),
              [](const auto& a, const auto& b) { return a[0] < b[0]; });
    float below = 0;
    for (const auto& [value, weight] : candidates) {
        below += weight;
        if (below >= 0.5f * total) return value;
    }
    return candidates.back()[0];
}

// The mean of each pixel's 3 × 3 neighbourhood, over the pixels with depth.
std::vector<float> meanOf3x3(const std::vector<float>& inverse, int w, int h) {
    std::vector<float> out(inverse.size());
    tbb::parallel_for(0, h, [&](int y) {
        for (int x = 0; x < w; ++x) {
            const std::size_t p = std::size_t(y) * w + x;
            if (inverse[p] <= 0) continue;
            float sum = 0;
            int count = 0;
            for (int qy = std::max(0, y - 1); qy <= std::min(h - 1, y + 1); ++qy) {
                for (int qx = std::max(0, x - 1); qx <= std::min(w - 1, x + 1); ++qx) {
                    const float v = inverse[std::size_t(qy) * w + qx];
                    if (v > 0) sum += v, ++count;
                }
            }
            out[p] = sum / float(count);
        }
    });
    return out;
}

// What one view's depth shows: its ramp pixels and what was counted; for a view to repair, its
// inverse depth and the range of its 9 × 9 neighbourhoods too (the sweep's bounds).
struct RampAnalysis {
    std::vector<std::uint8_t> ramp;
    DepthRepairStats stats;
    std::vector<float> inverse;
    WindowRange window;
};

// The steps of more than `threshold` between 4-neighbours, and those of them sharp: the step
// makes at least 80 % of the rise over the pixel before and after it, or each side of it is
// straight in inverse depth over its three pixels (two planes meeting: exact depth beside a
// slanted surface, whose own rise may be large); a ramp spreads the step over several pixels
// and bends both sides. Rises against the step's sign (a one-pixel line) do not count; a step
// as large as the differences on both sides of it is a grazing plane's, no edge.
void countSteps(const std::vector<float>& inverse, int w, int h, float threshold,
                DepthRepairStats& stats) {
    const auto at = [&](int x, int y) { return inverse[std::size_t(y) * w + x]; };
    const auto inside = [&](int x, int y) { return x >= 0 && y >= 0 && x < w && y < h; };
    // Whether p, q, r (all with depth) lie on a line, against the size of the step beside them.
    const auto straight = [](float p, float q, float r, float size) {
        return p > 0 && q > 0 && r > 0 && std::abs(p - 2 * q + r) <= kStraightSide * size;
    };
    for (const auto [dx, dy] : {std::array<int, 2>{1, 0}, std::array<int, 2>{0, 1}}) {
        for (int y = dy; y + 2 * dy < h; ++y) {
            for (int x = dx; x + 2 * dx < w; ++x) {
                const float a = at(x - dx, y - dy), b = at(x, y), c = at(x + dx, y + dy),
                            d = at(x + 2 * dx, y + 2 * dy);
                if (!(a > 0 && b > 0 && c > 0 && d > 0)) continue;
                const float step = c - b;
                if (!(std::abs(step) > threshold * std::max(b, c))) continue;
                const float sign = step > 0 ? 1.0f : -1.0f;
                const float before = std::max(0.0f, sign * (b - a));
                const float after = std::max(0.0f, sign * (d - c));
                // Equal differences on both sides: a plane seen at a grazing angle, whose
                // inverse depth is linear, not an edge.
                const float size = std::abs(step);
                if (std::min(before, after) >= 0.8f * size &&
                    std::max(before, after) <= 1.25f * size) {
                    continue;
                }
                ++stats.steps;
                const bool sides_straight = inside(x - 2 * dx, y - 2 * dy) &&
                                            inside(x + 3 * dx, y + 3 * dy) &&
                                            straight(at(x - 2 * dx, y - 2 * dy), a, b, size) &&
                                            straight(c, d, at(x + 3 * dx, y + 3 * dy), size);
                stats.sharp_steps +=
                    sides_straight || std::abs(step) >= 0.8f * (std::abs(step) + before + after);
            }
        }
    }
}

RampAnalysis analyseRamps(const View& view, const DepthRepairSettings& s) {
    RampAnalysis a;
    DepthRepairStats& stats = a.stats;
    stats.input = view.camera().name;
    const int w = view.depth.width, h = view.depth.height;
    a.inverse = inverseDepthOf(view.depth);
    const std::vector<float>& inverse = a.inverse;
    a.window = windowRange(inverse, w, h, kRun - 1);
    const auto inZone = [&](std::size_t p) { return a.window.spans(p, s.edge_threshold); };
    stats.noise = estimateNoise(inverse, a.window, s.edge_threshold, w, h);
    countSteps(inverse, w, h, s.edge_threshold, stats);
    // Noisy depth is tested for linearity after a 3 × 3 mean, which divides the noise by 3;
    // linear within the noise left (4σ, at least kMinTolerance).
    const bool noisy = stats.noise > kSmoothedNoise;
    const std::vector<float> tested = noisy ? meanOf3x3(inverse, w, h) : std::vector<float>{};
    const std::vector<float>& runs = noisy ? tested : inverse;
    const float tolerance = float(std::max(4 * stats.noise / (noisy ? 3 : 1), kMinTolerance));
    a.ramp.assign(inverse.size(), 0);
    tbb::parallel_for(0, h, [&](int y) {
        for (int x = 0; x < w; ++x) {
            const std::size_t p = std::size_t(y) * w + x;
            if (!inZone(p) || inverse[p] <= 0) continue;
            const float along_x = bestRunResidual(runs, w, h, x, y, 1, 0);
            const float along_y = bestRunResidual(runs, w, h, x, y, 0, 1);
            // No complete run (beside a hole or the border): nothing to tell it by.
            const auto unreliable = [&](float r) { return std::isfinite(r) && r > tolerance; };
            a.ramp[p] = unreliable(along_x) || unreliable(along_y);
        }
    });
    for (std::size_t p = 0; p < a.ramp.size(); ++p) {
        stats.edge_zone_pixels += inZone(p) && inverse[p] > 0;
        stats.ramp_pixels += a.ramp[p];
    }
    stats.repaired = s.mode == DepthRepair::On ||
                     (s.mode == DepthRepair::Auto && stats.ramp_pixels > 0 &&
                      stats.steps >= kMinSteps && stats.sharpShare() < double(s.sharp_share));
    if (!stats.repaired) a.inverse = {}, a.window = {};  // a neighbour needs its ramp alone
    return a;
}

// A view's display-encoded colour, bilinearly sampled.
struct EncodedImage {
    int width = 0, height = 0;
    std::vector<float> rgb;

    explicit EncodedImage(const View& view)
        : width(view.color.width), height(view.color.height), rgb(view.color.pixels.size()) {
        for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = linearToSrgb(view.color.pixels[i]);
    }
    // At a pixel position (centres at +0.5), clamped to the image.
    std::array<float, 3> sample(const Vec2d& px) const {
        const double fx = std::clamp(px.x() - 0.5, 0.0, double(width - 1));
        const double fy = std::clamp(px.y() - 0.5, 0.0, double(height - 1));
        const int x0 = std::min(int(fx), width - 2 < 0 ? 0 : width - 2);
        const int y0 = std::min(int(fy), height - 2 < 0 ? 0 : height - 2);
        const int x1 = std::min(x0 + 1, width - 1), y1 = std::min(y0 + 1, height - 1);
        const float tx = float(fx - x0), ty = float(fy - y0);
        std::array<float, 3> out{};
        for (int c = 0; c < 3; ++c) {
            const auto at = [&](int x, int y) { return rgb[3 * (std::size_t(y) * width + x) + c]; };
            out[std::size_t(c)] = (1 - ty) * ((1 - tx) * at(x0, y0) + tx * at(x1, y0)) +
                                  ty * ((1 - tx) * at(x0, y1) + tx * at(x1, y1));
        }
        return out;
    }
    const float* at(std::size_t p) const { return &rgb[3 * p]; }
};

// The photo-consistency cost of a ramp pixel at an inverse depth: the mean colour distance
// (sRGB, per channel) to the best half of the neighbours that see the point; infinity where
// fewer than two see it. A neighbour whose own depth there is well in front of the point sees
// something else and does not count, unless that depth lies on a ramp of its own (a soft
// edge's depth is no evidence of an occluder).
class RampCoster {
  public:
    RampCoster(const LightField& lf, const std::vector<EncodedImage>& images,
               const std::vector<RampAnalysis>& analyses, int ref, std::vector<int> neighbours)
        : m_lf(lf),
          m_images(images),
          m_analyses(analyses),
          m_ref(ref),
          m_neighbours(std::move(neighbours)) {}

    float cost(int x, int y, float inverse, std::vector<float>& scratch) const {
        const Camera& cam = m_lf.views[std::size_t(m_ref)].camera();
        const Vec3d point = cam.unproject({x + 0.5, y + 0.5}, 1.0 / double(inverse));
        const float* own = m_images[std::size_t(m_ref)].at(std::size_t(y) * cam.width + x);
        scratch.clear();
        for (const int n : m_neighbours) {
            const View& other = m_lf.views[std::size_t(n)];
            const auto seen = other.camera().project(point);
            if (!seen) continue;
            const int sx = std::clamp(int(seen->pixel.x()), 0, other.depth.width - 1);
            const int sy = std::clamp(int(seen->pixel.y()), 0, other.depth.height - 1);
            const std::size_t q = std::size_t(sy) * other.depth.width + sx;
            const float z = other.depth.pixels[q];
            const bool occluded = isValidDepth(z) && double(z) < kOccluderShare * seen->depth;
            if (occluded && !m_analyses[std::size_t(n)].ramp[q]) continue;
            const auto c = m_images[std::size_t(n)].sample(seen->pixel);
            scratch.push_back(
                (std::abs(c[0] - own[0]) + std::abs(c[1] - own[1]) + std::abs(c[2] - own[2])) / 3);
        }
        if (scratch.size() < 2) return std::numeric_limits<float>::infinity();
        const std::size_t half = (scratch.size() + 1) / 2;
        std::partial_sort(scratch.begin(), scratch.begin() + long(half), scratch.end());
        float sum = 0;
        for (std::size_t i = 0; i < half; ++i) sum += scratch[i];
        return sum / float(half);
    }

  private:
    static constexpr double kOccluderShare = 0.9;
    const LightField& m_lf;
    const std::vector<EncodedImage>& m_images;
    const std::vector<RampAnalysis>& m_analyses;
    int m_ref;
    std::vector<int> m_neighbours;
};

struct Choice {
    float inverse = 0;
    bool swept = false;  // found by the sweep, not the side
    // The sweep's plateau: the inverse depths that agree about as well as the best.
    float lo = 0, hi = 0;
};

// The inverse depth the neighbours' colours agree with best over a sweep of the ramp range (from
// the farthest of the pixel's 9 × 9 neighbourhood to kThinReach times its rise above it, or
// kPeakReach at an unconfirmed peak, since a thin object's blurred peak falls short of its own
// depth): the middle of the run of steps about the best that are as good within kPlateau (a
// uniformly coloured object matches over a range of depths). The colour-guided side where it is
// about as good (the neighbours cannot tell on uniform colour). 0 where neither is known.
Choice bestInverse(const RampCoster& coster, const WindowRange& window, std::size_t p, int x, int y,
                   float side, bool unconfirmed_peak, std::vector<float>& scratch) {
    // A side the neighbours agree with within the margin no swept depth can beat.
    const float side_cost = side > 0 ? coster.cost(x, y, side, scratch) : 0.0f;
    if (side > 0 && !(side_cost > kSideMargin)) return {side, false};
    const float reach = unconfirmed_peak ? kPeakReach : kThinReach;
    const int steps = unconfirmed_peak ? kPeakSweepSteps : kSweepSteps;
    const float lo = window.lo[p], hi = lo + reach * (window.hi[p] - lo);
    std::array<float, kPeakSweepSteps> costs{};
    int best = -1;
    const float step = (hi - lo) / float(steps - 1);
    for (int k = 0; k < steps; ++k) {
        costs[std::size_t(k)] = coster.cost(x, y, lo + step * float(k), scratch);
        if (std::isfinite(costs[std::size_t(k)]) &&
            (best < 0 || costs[std::size_t(k)] < costs[std::size_t(best)])) {
            best = k;
        }
    }
    if (best < 0) return {side, false};
    const float best_cost = costs[std::size_t(best)];
    // The side stands unless the neighbours see it and agree with another depth better.
    if (side > 0 && !(side_cost > best_cost + kSideMargin)) return {side, false};
    int first = best, last = best;
    while (first > 0 && costs[std::size_t(first - 1)] <= best_cost + kPlateau) --first;
    while (last + 1 < steps && costs[std::size_t(last + 1)] <= best_cost + kPlateau) ++last;
    const float chosen = lo + step * 0.5f * float(first + last);
    if (best_cost <= kMaxCost) {
        return {chosen, true, lo + step * (float(first) - 0.5f), lo + step * (float(last) + 0.5f)};
    }
    return {side, false};
}

// Each swept pixel's depth from the plateaus of the swept pixels of its colour within
// kSmoothRadius: the inverse depth most of them (colour-weighted) hold in their plateaus. A
// thin object's pixels lie at about one depth, and each one's plateau holds it, but off the
// object's centre a pixel's plateau is shifted one way, its mirror across the centre's the
// other way.
void settleSwept(std::vector<float>& inverse, const std::vector<Choice>& choices,
                 const std::vector<float>& encoded, int w, int h, const DepthRepairSettings& s) {
    const float colour_scale = -0.5f / (s.color_sigma * s.color_sigma);
    tbb::parallel_for(0, h, [&](int y) {
        std::vector<std::array<float, 2>> events;  // (inverse depth, ± weight)
        for (int x = 0; x < w; ++x) {
            const std::size_t p = std::size_t(y) * w + x;
            if (!choices[p].swept) continue;
            events.clear();
            const float* own = &encoded[3 * p];
            for (int qy = std::max(0, y - kSmoothRadius); qy <= std::min(h - 1, y + kSmoothRadius);
                 ++qy) {
                for (int qx = std::max(0, x - kSmoothRadius);
                     qx <= std::min(w - 1, x + kSmoothRadius); ++qx) {
                    const std::size_t q = std::size_t(qy) * w + qx;
                    if (!choices[q].swept) continue;
                    const float* c = &encoded[3 * q];
                    const float dc = squaredDistance(c, own);
                    const float weight = std::exp(colour_scale * dc);
                    events.push_back({choices[q].lo, weight});
                    events.push_back({choices[q].hi, -weight});
                }
            }
            // Ends before starts at the same depth: touching plateaus do not overlap.
            std::sort(events.begin(), events.end(), [](const auto& a, const auto& b) {
                return a[0] < b[0] || (a[0] == b[0] && a[1] < b[1]);
            });
            float cover = 0, best = 0, from = 0, to = 0;
            for (std::size_t k = 0; k < events.size(); ++k) {
                cover += events[k][1];
                if (cover > best && k + 1 < events.size()) {
                    best = cover, from = events[k][0], to = events[k + 1][0];
                }
            }
            if (best > 0) inverse[p] = 0.5f * (from + to);
        }
    });
}

}  // namespace

std::vector<DepthRepairResult> repairedDepths(const LightField& lf, const DepthRepairSettings& s) {
    std::vector<DepthRepairResult> results(lf.views.size());
    if (s.mode == DepthRepair::Off) return results;
    std::vector<RampAnalysis> analyses;
    bool any = false;
    for (std::size_t i = 0; i < lf.views.size(); ++i) {
        analyses.push_back(analyseRamps(lf.views[i], s));
        any = any || analyses.back().stats.repaired;
    }
    if (!any) {
        for (std::size_t i = 0; i < lf.views.size(); ++i) results[i].stats = analyses[i].stats;
        return results;
    }
    std::vector<EncodedImage> images;
    images.reserve(lf.views.size());
    for (const View& v : lf.views) images.emplace_back(v);
    const std::vector<Camera> cameras = lf.cameras();
    AnalysisSettings neighbourhood;
    neighbourhood.neighbours = s.neighbours;
    for (std::size_t i = 0; i < lf.views.size(); ++i) {
        RampAnalysis& a = analyses[i];
        DepthRepairResult& result = results[i];
        result.stats = a.stats;
        if (!a.stats.repaired) continue;
        const View& view = lf.views[i];
        const int w = view.depth.width, h = view.depth.height;
        const RampCoster coster(lf, images, analyses, int(i),
                                vd::analysisNeighbours(cameras, int(i), neighbourhood));
        std::vector<float> repaired = a.inverse;
        std::vector<float> reliable = a.inverse;
        for (std::size_t p = 0; p < reliable.size(); ++p) {
            if (a.ramp[p]) reliable[p] = 0;
        }
        const std::vector<float> reliable_hi = windowRange(reliable, w, h, kRun - 1).hi;
        std::vector<Choice> choices(repaired.size());
        tbb::parallel_for(0, h, [&](int y) {
            std::vector<std::array<float, 2>> candidates;
            std::vector<float> scratch;
            for (int x = 0; x < w; ++x) {
                const std::size_t p = std::size_t(y) * w + x;
                if (!a.ramp[p]) continue;
                const float side =
                    sideOf(a.inverse, a.ramp, images[i].rgb, w, h, x, y, s, candidates);
                const bool unconfirmed_peak =
                    !sameSurface(reliable_hi[p], a.window.hi[p], s.edge_threshold);
                choices[p] =
                    bestInverse(coster, a.window, p, x, y, side, unconfirmed_peak, scratch);
                repaired[p] = choices[p].inverse;
            }
        });
        settleSwept(repaired, choices, images[i].rgb, w, h, s);
        result.depth = view.depth;
        for (std::size_t p = 0; p < repaired.size(); ++p) {
            if (!a.ramp[p]) continue;
            // Without evidence (no side, no neighbour that sees it) the pixel keeps its depth.
            if (repaired[p] > 0 && repaired[p] != a.inverse[p]) {
                result.depth.pixels[p] = 1.0f / repaired[p];
                ++result.stats.changed;
            } else {
                ++result.stats.kept;
            }
        }
    }
    return results;
}

std::vector<DepthRepairStats> repairDepth(LightField& light_field, const DepthRepairSettings& s) {
    std::vector<DepthRepairResult> results = repairedDepths(light_field, s);
    std::vector<DepthRepairStats> stats;
    for (std::size_t i = 0; i < results.size(); ++i) {
        View& view = light_field.views[i];
        if (results[i].stats.repaired) {
            view.depth = std::move(results[i].depth);
        }
        stats.push_back(results[i].stats);
    }
    return stats;
}

const char* depthRepairName(DepthRepair mode) {
    switch (mode) {
        case DepthRepair::Auto:
            return "auto";
        case DepthRepair::On:
            return "on";
        case DepthRepair::Off:
            return "off";
    }
    return "?";
}

std::optional<DepthRepair> depthRepairFromName(const std::string& name) {
    for (const DepthRepair mode : {DepthRepair::Auto, DepthRepair::On, DepthRepair::Off}) {
        if (name == depthRepairName(mode)) return mode;
    }
    return std::nullopt;
}

}  // namespace odibr
