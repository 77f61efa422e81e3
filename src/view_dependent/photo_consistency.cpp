#include "view_dependent/photo_consistency.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "odibr/depth_codec.h"

namespace odibr::vd {
namespace {

constexpr int kPatchRadius = 2;          // 5 × 5 patches
constexpr float kColourWeight = 4;       // of the patch means' difference in the cost
constexpr float kMinCoverage = 0.8f;     // of a patch's pixels a neighbour must see
constexpr int kMinSeeing = 2;            // neighbours that must see a point to judge it
constexpr float kVarianceFloor = 1e-6f;  // below it a warped patch counts as flat
constexpr double kReflectedReach = 4;    // the sweep's far end over the farthest recorded depth

// Sums over the (2r + 1)² window around each pixel, clipped at the image's borders.
void boxSum(const std::vector<float>& in, std::vector<float>& out, int w, int h,
            std::vector<float>& rows) {
    const int r = kPatchRadius;
    rows.resize(std::max(rows.size(), std::size_t(w) * h));
    out.resize(std::max(out.size(), std::size_t(w) * h));
    for (int y = 0; y < h; ++y) {
        const float* src = &in[std::size_t(y) * w];
        float* dst = &rows[std::size_t(y) * w];
        float s = 0;
        for (int x = 0; x <= std::min(r, w - 1); ++x) s += src[x];
        for (int x = 0; x < w; ++x) {
            dst[x] = s;
            if (x + r + 1 < w) s += src[x + r + 1];
            if (x - r >= 0) s -= src[x - r];
        }
    }
    std::vector<float> acc(std::size_t(w), 0.0f);
    for (int y = 0; y <= std::min(r, h - 1); ++y) {
        for (int x = 0; x < w; ++x) acc[x] += rows[std::size_t(y) * w + x];
    }
    for (int y = 0; y < h; ++y) {
        float* dst = &out[std::size_t(y) * w];
        for (int x = 0; x < w; ++x) dst[x] = acc[x];
        if (y + r + 1 < h) {
            const float* add = &rows[std::size_t(y + r + 1) * w];
            for (int x = 0; x < w; ++x) acc[x] += add[x];
        }
        if (y - r >= 0) {
            const float* sub = &rows[std::size_t(y - r) * w];
            for (int x = 0; x < w; ++x) acc[x] -= sub[x];
        }
    }
}

// Pixels of the window around x inside [0, n).
int windowCount(int x, int n) {
    return std::min(x + kPatchRadius, n - 1) - std::max(x - kPatchRadius, 0) + 1;
}

// The reference camera's patch statistics.
struct ReferencePatches {
    std::vector<float> mean_luma, sigma_luma, mean_r, mean_g, mean_b;
};

ReferencePatches referencePatches(const AnalysisImage& img) {
    const int w = img.width, h = img.height;
    const std::size_t n = std::size_t(w) * h;
    std::vector<float> squares(n), rows, sum;
    for (std::size_t p = 0; p < n; ++p) squares[p] = img.luma[p] * img.luma[p];
    ReferencePatches out;
    const auto mean = [&](const std::vector<float>& plane, std::vector<float>& result) {
        boxSum(plane, sum, w, h, rows);
        result.resize(n);
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                const std::size_t p = std::size_t(y) * w + x;
                result[p] = sum[p] / float(windowCount(x, w) * windowCount(y, h));
            }
        }
    };
    mean(img.luma, out.mean_luma);
    mean(squares, out.sigma_luma);
    for (std::size_t p = 0; p < n; ++p) {
        const float m = out.mean_luma[p];
        out.sigma_luma[p] = std::sqrt(std::max(0.0f, out.sigma_luma[p] - m * m));
    }
    mean(img.r, out.mean_r);
    mean(img.g, out.mean_g);
    mean(img.b, out.mean_b);
    return out;
}

// A neighbour as seen from the reference camera: a reference-frame point ray / w (w the
// inverse depth) lies at (M · ray + w · t) / w in the neighbour's frame, and projection is
// blind to the scale, so the pixel follows from M · ray + w · t.
struct Neighbour {
    const Camera* cam;
    const AnalysisImage* img;
    Eigen::Matrix3f M;
    Vec3f t;
    bool pinhole;  // undistorted perspective: projected inline

    bool project(const Vec3f& ray, float inverse_depth, float& u, float& v) const {
        const Vec3f p = M * ray + inverse_depth * t;
        if (pinhole) {
            if (!(p.z() > 1e-6f * p.norm())) return false;
            const float iz = 1.0f / p.z();
            u = float(cam->fx) * p.x() * iz + float(cam->cx);
            v = float(cam->fy) * p.y() * iz + float(cam->cy);
        } else {
            const auto px = cam->projectCamera(p.cast<double>());
            if (!px) return false;
            u = float(px->x()), v = float(px->y());
        }
        return u >= 0 && v >= 0 && u < float(cam->width) && v < float(cam->height);
    }

    // Bilinear luma, r, g, b at a continuous pixel position inside the image.
    void sample(float u, float v, float* out) const {
        const int w = img->width, h = img->height;
        const float fx = std::clamp(u - 0.5f, 0.0f, float(w - 1)),
                    fy = std::clamp(v - 0.5f, 0.0f, float(h - 1));
        const int x0 = std::min(int(fx), w - 2 < 0 ? 0 : w - 2),
                  y0 = std::min(int(fy), h - 2 < 0 ? 0 : h - 2);
        const int x1 = std::min(x0 + 1, w - 1), y1 = std::min(y0 + 1, h - 1);
        const float ax = fx - float(x0), ay = fy - float(y0);
        const std::size_t p00 = std::size_t(y0) * w + x0, p01 = std::size_t(y0) * w + x1,
                          p10 = std::size_t(y1) * w + x0, p11 = std::size_t(y1) * w + x1;
        const std::vector<float>* planes[4] = {&img->luma, &img->r, &img->g, &img->b};
        for (int c = 0; c < 4; ++c) {
            const std::vector<float>& q = *planes[c];
            out[c] = (1 - ay) * ((1 - ax) * q[p00] + ax * q[p01]) +
                     ay * ((1 - ax) * q[p10] + ax * q[p11]);
        }
    }
};

std::vector<Neighbour> neighboursOf(const LightField& lf, const std::vector<AnalysisImage>& images,
                                    int ref, const std::vector<int>& ids) {
    const Camera& r = lf.views[ref].camera();
    std::vector<Neighbour> out;
    for (int id : ids) {
        const Camera& c = lf.views[id].camera();
        Neighbour n;
        n.cam = &c;
        n.img = &images[id];
        n.M = (c.R_wc.transpose() * r.R_wc).cast<float>();
        n.t = (c.R_wc.transpose() * (r.C - c.C)).cast<float>();
        n.pinhole = c.projection == Projection::Perspective && c.distortion.isZero();
        out.push_back(n);
    }
    return out;
}

// The patch cost from a neighbour's sums over the patch (warped luma, its square, its product
// with the reference luma, colour) and the reference's patch statistics.
float patchCost(float seen, const float* sums, const ReferencePatches& ref, std::size_t p) {
    const float inv = 1.0f / seen;
    const float mean_w = sums[0] * inv;
    const float var_w = std::max(0.0f, sums[1] * inv - mean_w * mean_w);
    const float mean_r = ref.mean_luma[p], sigma_r = ref.sigma_luma[p];
    const float cov = sums[2] * inv - mean_r * mean_w;
    const float zncc = var_w > kVarianceFloor && sigma_r > 0
                           ? std::clamp(cov / (sigma_r * std::sqrt(var_w)), -1.0f, 1.0f)
                           : 0.0f;
    const float colour =
        (std::abs(sums[3] * inv - ref.mean_r[p]) + std::abs(sums[4] * inv - ref.mean_g[p]) +
         std::abs(sums[5] * inv - ref.mean_b[p])) /
        3.0f;
    return 1.0f - zncc + kColourWeight * colour;
}

// The mean of the best half of the costs of the neighbours that see the point.
float aggregate(float* costs, int count) {
    int seen = 0;
    for (int i = 0; i < count; ++i) {
        if (costs[i] < kNotJudged) costs[seen++] = costs[i];
    }
    if (seen < kMinSeeing) return kNotJudged;
    std::sort(costs, costs + seen);
    const int best = (seen + 1) / 2;
    float sum = 0;
    for (int i = 0; i < best; ++i) sum += costs[i];
    return sum / float(best);
}

// The per-pixel geometry of a sweep: the reference ray (point at depth value 1) and the range
// of inverse depths, from near_factor × the own depth to the far range.
struct SweepRays {
    std::vector<Vec3f> ray;
    std::vector<float> inverse_near, inverse_own;  // 0 where the pixel is not swept
    float inverse_far = 0;
};

SweepRays sweepRays(const LightField& lf, int ref, const AnalysisSettings& settings) {
    const View& view = lf.views[ref];
    const Camera& cam = view.camera();
    const std::size_t n = std::size_t(cam.width) * cam.height;
    SweepRays s;
    s.ray.resize(n);
    s.inverse_near.assign(n, 0.0f);
    s.inverse_own.assign(n, 0.0f);
    s.inverse_far = float(1.0 / sweepFar(lf));
    for (int y = 0; y < cam.height; ++y) {
        for (int x = 0; x < cam.width; ++x) {
            const std::size_t p = std::size_t(y) * cam.width + x;
            s.ray[p] = cam.unprojectCamera({x + 0.5, y + 0.5}, 1.0).cast<float>();
            const float z = view.depth.pixels[p];
            if (!isValidDepth(z)) continue;
            const float near = 1.0f / (float(settings.near_factor) * z);
            if (!(near > s.inverse_far)) continue;
            s.inverse_near[p] = near;
            s.inverse_own[p] = 1.0f / z;
        }
    }
    return s;
}

// The inverse depth of sweep position s in [0, 1] for pixel p.
float inverseAt(const SweepRays& rays, std::size_t p, float s) {
    return rays.inverse_near[p] + (rays.inverse_far - rays.inverse_near[p]) * s;
}

// Every neighbour's patch costs for per-pixel inverse depths (0: not judged), into
// costs[j · pixels + p].
class PatchCoster {
  public:
    PatchCoster(const AnalysisImage& ref_img, const ReferencePatches& ref, const SweepRays& rays)
        : m_img(ref_img), m_ref(ref), m_rays(rays) {
        const std::size_t n = std::size_t(ref_img.width) * ref_img.height;
        for (auto& plane : m_planes) plane.resize(n);
        for (auto& plane : m_sums) plane.resize(n);
        m_centre.resize(n);
    }

    // Costs are computed where `wanted` is set (everywhere without it); `inverse` must be
    // set wherever a wanted pixel's patch reaches.
    void costs(const std::vector<Neighbour>& neighbours, const std::vector<float>& inverse,
               const std::vector<std::uint8_t>* wanted, std::vector<float>& out) {
        const int w = m_img.width, h = m_img.height;
        const std::size_t n = std::size_t(w) * h;
        out.assign(n * neighbours.size(), kNotJudged);
        // Only the band of rows with points to warp, and the rows their patches reach: rows
        // beyond hold no samples, so sums over the band alone equal sums over the image.
        int first = h, last = -1;
        for (int y = 0; y < h; ++y) {
            const float* row = &inverse[std::size_t(y) * w];
            if (std::any_of(row, row + w, [](float v) { return v > 0; })) {
                first = std::min(first, y);
                last = y;
            }
        }
        if (last < 0) return;
        const int band_lo = std::max(0, first - kPatchRadius);
        const int band_hi = std::min(h, last + kPatchRadius + 1);
        const std::size_t offset = std::size_t(band_lo) * w;
        const std::size_t band_n = std::size_t(band_hi - band_lo) * w;
        for (std::size_t j = 0; j < neighbours.size(); ++j) {
            const Neighbour& nb = neighbours[j];
            for (std::size_t i = 0; i < band_n; ++i) {
                const std::size_t p = offset + i;
                float u, v, s[4];
                const bool seen = inverse[p] > 0 && nb.project(m_rays.ray[p], inverse[p], u, v);
                m_centre[p] = seen;
                if (!seen) {
                    for (auto& plane : m_planes) plane[i] = 0;
                    continue;
                }
                nb.sample(u, v, s);
                m_planes[0][i] = 1;
                m_planes[1][i] = s[0];
                m_planes[2][i] = s[0] * s[0];
                m_planes[3][i] = s[0] * m_img.luma[p];
                m_planes[4][i] = s[1];
                m_planes[5][i] = s[2];
                m_planes[6][i] = s[3];
            }
            for (int c = 0; c < 7; ++c) {
                boxSum(m_planes[c], m_sums[c], w, band_hi - band_lo, m_rows);
            }
            float* dst = &out[j * n];
            for (int y = first; y <= last; ++y) {
                const int count_y = windowCount(y, h);
                for (int x = 0; x < w; ++x) {
                    const std::size_t p = std::size_t(y) * w + x;
                    const std::size_t i = p - offset;
                    const float seen = m_sums[0][i];
                    if ((wanted && !(*wanted)[p]) || !m_centre[p] ||
                        seen < kMinCoverage * float(windowCount(x, w) * count_y))
                        continue;
                    const float sums[6] = {m_sums[1][i], m_sums[2][i], m_sums[3][i],
                                           m_sums[4][i], m_sums[5][i], m_sums[6][i]};
                    dst[p] = patchCost(seen, sums, m_ref, p);
                }
            }
        }
    }

  private:
    const AnalysisImage& m_img;
    const ReferencePatches& m_ref;
    const SweepRays& m_rays;
    std::array<std::vector<float>, 7> m_planes, m_sums;
    std::vector<std::uint8_t> m_centre;
    std::vector<float> m_rows;
};

}  // namespace

AnalysisImage analysisImageOf(const View& view) {
    const Image& c = view.color;
    AnalysisImage img;
    img.width = c.width, img.height = c.height;
    const std::size_t n = c.pixelCount();
    img.r.resize(n), img.g.resize(n), img.b.resize(n), img.luma.resize(n);
    for (std::size_t p = 0; p < n; ++p) {
        const float r = linearToSrgb(std::clamp(c.pixels[3 * p], 0.0f, 1.0f));
        const float g = linearToSrgb(std::clamp(c.pixels[3 * p + 1], 0.0f, 1.0f));
        const float b = linearToSrgb(std::clamp(c.pixels[3 * p + 2], 0.0f, 1.0f));
        img.r[p] = r, img.g[p] = g, img.b[p] = b;
        img.luma[p] = 0.2126f * r + 0.7152f * g + 0.0722f * b;
    }
    return img;
}

std::vector<int> analysisNeighbours(const std::vector<Camera>& cameras, int ref,
                                    const AnalysisSettings& settings) {
    const Camera& r = cameras[ref];
    const double min_cos = std::cos(settings.max_axis_angle_deg * M_PI / 180.0);
    std::vector<std::pair<double, int>> candidates;
    for (int i = 0; i < int(cameras.size()); ++i) {
        if (i == ref) continue;
        const Camera& c = cameras[i];
        const Vec3d a = r.windowAxis(), b = c.windowAxis();
        const bool omni = a.squaredNorm() == 0 || b.squaredNorm() == 0;
        if (!omni && a.dot(b) < min_cos) continue;
        const double distance = (c.C - r.C).norm();
        if (!(distance > 0)) continue;  // a camera at the same centre shows no parallax
        candidates.emplace_back(distance, i);
    }
    std::sort(candidates.begin(), candidates.end());
    if (int(candidates.size()) > settings.neighbours) candidates.resize(settings.neighbours);
    std::vector<int> out;
    for (const auto& c : candidates) out.push_back(c.second);
    return out;
}

double sweepFar(const LightField& light_field) {
    double far = 0;  // declared ranges are often loose: what the inputs record counts
    for (const View& v : light_field.views) {
        for (float z : v.depth.pixels) {
            if (isValidDepth(z)) far = std::max(far, double(z));
        }
    }
    // Reflected content lies as far as the path to the mirror and on to the surface, beyond
    // any depth a camera records.
    return kReflectedReach * far;
}

SweepEvidence sweepView(const LightField& light_field, const std::vector<AnalysisImage>& images,
                        int ref, const std::vector<int>& neighbour_ids,
                        const AnalysisSettings& settings) {
    const AnalysisImage& img = images[ref];
    const std::size_t n = std::size_t(img.width) * img.height;
    const ReferencePatches patches = referencePatches(img);
    const SweepRays rays = sweepRays(light_field, ref, settings);
    const std::vector<Neighbour> neighbours = neighboursOf(light_field, images, ref, neighbour_ids);
    const int count = int(neighbours.size());

    SweepEvidence ev;
    ev.width = img.width, ev.height = img.height;
    ev.texture = patches.sigma_luma;
    ev.own_cost.assign(n, kNotJudged);
    ev.best_cost.assign(n, kNotJudged);
    ev.best_depth.assign(n, 0.0f);
    if (count < kMinSeeing) return ev;

    PatchCoster coster(img, patches, rays);
    std::vector<float> costs, scratch(count);
    const auto aggregated = [&](std::size_t p) {
        for (int j = 0; j < count; ++j) scratch[j] = costs[std::size_t(j) * n + p];
        return aggregate(scratch.data(), count);
    };
    coster.costs(neighbours, rays.inverse_own, nullptr, costs);
    for (std::size_t p = 0; p < n; ++p) {
        if (rays.inverse_own[p] > 0) ev.own_cost[p] = aggregated(p);
    }

    // Only pixels that could become seeds are swept: textured, judged, and with an own-depth
    // cost above the gain a seed needs (costs are never negative), which leaves out most of a
    // Lambertian scene. Their patches reach 2 pixels further.
    const int w = img.width, h = img.height;
    std::vector<std::uint8_t> swept(n, 0), reached(n, 0);
    for (std::size_t p = 0; p < n; ++p) {
        swept[p] = rays.inverse_near[p] > 0 && ev.texture[p] >= float(settings.min_texture) &&
                   ev.own_cost[p] < kNotJudged && ev.own_cost[p] > float(settings.min_cost_gain);
    }
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            if (!swept[std::size_t(y) * w + x]) continue;
            for (int v = std::max(0, y - kPatchRadius); v <= std::min(h - 1, y + kPatchRadius); ++v)
                for (int u = std::max(0, x - kPatchRadius); u <= std::min(w - 1, x + kPatchRadius);
                     ++u)
                    reached[std::size_t(v) * w + u] = 1;
        }
    }
    if (std::find(swept.begin(), swept.end(), 1) == swept.end()) return ev;

    std::vector<float> inverse(n, 0.0f);
    std::vector<int> best_step(n, -1);
    const int steps = std::max(2, settings.depth_steps);
    for (int k = 0; k < steps; ++k) {
        const float s = float(k) / float(steps - 1);
        for (std::size_t p = 0; p < n; ++p) {
            inverse[p] = reached[p] && rays.inverse_near[p] > 0 ? inverseAt(rays, p, s) : 0.0f;
        }
        coster.costs(neighbours, inverse, &swept, costs);
        for (std::size_t p = 0; p < n; ++p) {
            if (!swept[p]) continue;
            const float cost = aggregated(p);
            if (cost < ev.best_cost[p]) {
                ev.best_cost[p] = cost;
                best_step[p] = k;
            }
        }
    }
    // Refinement half a step either side of the best, at each pixel's own sweep position
    // (pixels a patch reaches but that are not swept take a swept neighbour's), then the
    // minimum from a parabola through the three.
    const float step = 1.0f / float(steps - 1);
    std::vector<float> position(n, -1.0f);
    for (std::size_t p = 0; p < n; ++p) {
        if (best_step[p] >= 0) position[p] = float(best_step[p]) * step;
    }
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const std::size_t p = std::size_t(y) * w + x;
            if (!reached[p] || position[p] >= 0) continue;
            for (int v = std::max(0, y - kPatchRadius);
                 v <= std::min(h - 1, y + kPatchRadius) && position[p] < 0; ++v)
                for (int u = std::max(0, x - kPatchRadius); u <= std::min(w - 1, x + kPatchRadius);
                     ++u)
                    if (best_step[std::size_t(v) * w + u] >= 0) {
                        position[p] = float(best_step[std::size_t(v) * w + u]) * step;
                        break;
                    }
        }
    }
    std::vector<float> half_costs[2];
    for (int side = 0; side < 2; ++side) {
        const float shift = (side == 0 ? -0.5f : 0.5f) * step;
        for (std::size_t p = 0; p < n; ++p) {
            inverse[p] = position[p] >= 0 && rays.inverse_near[p] > 0
                             ? inverseAt(rays, p, std::clamp(position[p] + shift, 0.0f, 1.0f))
                             : 0.0f;
        }
        coster.costs(neighbours, inverse, &swept, costs);
        half_costs[side].assign(n, kNotJudged);
        for (std::size_t p = 0; p < n; ++p) {
            if (swept[p] && best_step[p] >= 0) half_costs[side][p] = aggregated(p);
        }
    }
    for (std::size_t p = 0; p < n; ++p) {
        if (best_step[p] < 0) continue;
        const float l = half_costs[0][p], c = ev.best_cost[p], r = half_costs[1][p];
        float offset = 0;  // in half steps
        if (l < kNotJudged && r < kNotJudged && l + r - 2 * c > 1e-9f) {
            offset = std::clamp(0.5f * (l - r) / (l + r - 2 * c), -1.0f, 1.0f);
        } else if (l < c || r < c) {
            offset = l < r ? -1.0f : 1.0f;
        }
        ev.best_cost[p] = std::min({c, l, r});
        const float s = std::clamp(position[p] + 0.5f * offset * step, 0.0f, 1.0f);
        ev.best_depth[p] = 1.0f / inverseAt(rays, p, s);
    }
    return ev;
}

bool isSeed(const SweepEvidence& ev, std::size_t p, float own_depth,
            const AnalysisSettings& settings) {
    return ev.texture[p] >= float(settings.min_texture) && ev.own_cost[p] < kNotJudged &&
           ev.best_cost[p] < float(settings.max_best_cost) &&
           ev.own_cost[p] - ev.best_cost[p] > float(settings.min_cost_gain) &&
           ev.best_depth[p] > float(settings.min_depth_ratio) * own_depth;
}

double seedShareOfSample(const LightField& light_field, const std::vector<AnalysisImage>& images,
                         int ref, const std::vector<int>& neighbour_ids,
                         const AnalysisSettings& settings, int stride) {
    const AnalysisImage& img = images[ref];
    const int w = img.width, h = img.height;
    const ReferencePatches patches = referencePatches(img);
    const SweepRays rays = sweepRays(light_field, ref, settings);
    const std::vector<Neighbour> neighbours = neighboursOf(light_field, images, ref, neighbour_ids);
    const int count = int(neighbours.size());
    if (count < kMinSeeing) return 0;
    const Image& depth = light_field.views[ref].depth;

    // One patch cost, every window pixel warped at its own sweep parameterisation.
    const auto patchCostAt = [&](const Neighbour& nb, int x, int y, auto&& inverse_of) {
        float sums[7] = {0, 0, 0, 0, 0, 0, 0};
        int inside = 0;
        bool centre = false;
        for (int dy = -kPatchRadius; dy <= kPatchRadius; ++dy) {
            for (int dx = -kPatchRadius; dx <= kPatchRadius; ++dx) {
                const int qx = x + dx, qy = y + dy;
                if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
                ++inside;
                const std::size_t q = std::size_t(qy) * w + qx;
                const float inv = inverse_of(q);
                float u, v, s[4];
                if (!(inv > 0) || !nb.project(rays.ray[q], inv, u, v)) continue;
                centre = centre || (dx == 0 && dy == 0);
                nb.sample(u, v, s);
                sums[0] += 1, sums[1] += s[0], sums[2] += s[0] * s[0];
                sums[3] += s[0] * img.luma[q], sums[4] += s[1], sums[5] += s[2], sums[6] += s[3];
            }
        }
        if (!centre || sums[0] < kMinCoverage * float(inside)) return kNotJudged;
        return patchCost(sums[0], sums + 1, patches, std::size_t(y) * w + x);
    };

    const int steps = std::max(2, settings.depth_steps / 3);
    std::vector<float> scratch(count);
    int sampled = 0, seeds = 0;
    for (int y = stride / 2; y < h; y += stride) {
        for (int x = stride / 2; x < w; x += stride) {
            const std::size_t p = std::size_t(y) * w + x;
            if (!(rays.inverse_near[p] > 0) || patches.sigma_luma[p] < settings.min_texture)
                continue;
            ++sampled;
            for (int j = 0; j < count; ++j) {
                scratch[j] = patchCostAt(neighbours[j], x, y,
                                         [&](std::size_t q) { return rays.inverse_own[q]; });
            }
            const float own = aggregate(scratch.data(), count);
            if (!(own < kNotJudged) || own < float(settings.min_cost_gain)) continue;
            float best = kNotJudged, best_inverse = 0;
            for (int k = 0; k < steps; ++k) {
                const float s = float(k) / float(steps - 1);
                const auto at = [&](std::size_t q) {
                    return rays.inverse_near[q] > 0 ? inverseAt(rays, q, s) : 0.0f;
                };
                for (int j = 0; j < count; ++j) scratch[j] = patchCostAt(neighbours[j], x, y, at);
                const float cost = aggregate(scratch.data(), count);
                if (cost < best) best = cost, best_inverse = at(p);
            }
            const float own_depth = depth.pixels[p];
            if (best < float(settings.max_best_cost) &&
                own - best > float(settings.min_cost_gain) &&
                1.0f / best_inverse > float(settings.min_depth_ratio) * own_depth)
                ++seeds;
        }
    }
    return sampled ? double(seeds) / sampled : 0.0;
}

}  // namespace odibr::vd
