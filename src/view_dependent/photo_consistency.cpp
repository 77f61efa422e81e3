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

// What a warped pixel adds to its patches' sums: seen (1 or 0), luma, luma², luma × the
// reference's luma, r, g, b, and a pad that keeps the terms of a pixel in one aligned block.
struct PatchTerms {
    alignas(32) float v[8] = {0, 0, 0, 0, 0, 0, 0, 0};

    PatchTerms& operator+=(const PatchTerms& o) {
        for (int i = 0; i < 8; ++i) v[i] += o.v[i];
        return *this;
    }
    PatchTerms& operator-=(const PatchTerms& o) {
        for (int i = 0; i < 8; ++i) v[i] -= o.v[i];
        return *this;
    }
};

// Sums over the (2r + 1)² window around each pixel, clipped at the image's borders.
template <typename T>
void boxSum(const std::vector<T>& in, std::vector<T>& out, int w, int h, std::vector<T>& rows) {
    const int r = kPatchRadius;
    rows.resize(std::max(rows.size(), std::size_t(w) * h));
    out.resize(std::max(out.size(), std::size_t(w) * h));
    for (int y = 0; y < h; ++y) {
        const T* src = &in[std::size_t(y) * w];
        T* dst = &rows[std::size_t(y) * w];
        T s{};
        for (int x = 0; x <= std::min(r, w - 1); ++x) s += src[x];
        for (int x = 0; x < w; ++x) {
            dst[x] = s;
            if (x + r + 1 < w) s += src[x + r + 1];
            if (x - r >= 0) s -= src[x - r];
        }
    }
    std::vector<T> acc(std::size_t(w), T{});
    for (int y = 0; y <= std::min(r, h - 1); ++y) {
        for (int x = 0; x < w; ++x) acc[x] += rows[std::size_t(y) * w + x];
    }
    for (int y = 0; y < h; ++y) {
        T* dst = &out[std::size_t(y) * w];
        for (int x = 0; x < w; ++x) dst[x] = acc[x];
        if (y + r + 1 < h) {
            const T* add = &rows[std::size_t(y + r + 1) * w];
            for (int x = 0; x < w; ++x) acc[x] += add[x];
        }
        if (y - r >= 0) {
            const T* sub = &rows[std::size_t(y - r) * w];
            for (int x = 0; x < w; ++x) acc[x] -= sub[x];
        }
    }
}

// Pixels of the window around x inside [0, n).
int windowCount(int x, int n) {
    return std::min(x + kPatchRadius, n - 1) - std::max(x - kPatchRadius, 0) + 1;
}

// One patch of the reference camera: its luma's mean and σ, its colour's mean.
struct PatchStats {
    float mean_luma, sigma_luma, mean_r, mean_g, mean_b;
};

// The reference camera's patch statistics, per pixel.
struct ReferencePatches {
    std::vector<float> mean_luma, sigma_luma, mean_r, mean_g, mean_b;

    [[nodiscard]] PatchStats at(std::size_t p) const {
        return {mean_luma[p], sigma_luma[p], mean_r[p], mean_g[p], mean_b[p]};
    }
};

// The statistics of the one patch around (x, y), summed directly.
PatchStats patchStatsAt(const AnalysisImage& img, int x, int y) {
    const int w = img.width, h = img.height;
    float sums[5] = {0, 0, 0, 0, 0};
    for (int qy = std::max(0, y - kPatchRadius); qy <= std::min(h - 1, y + kPatchRadius); ++qy) {
        for (int qx = std::max(0, x - kPatchRadius); qx <= std::min(w - 1, x + kPatchRadius);
             ++qx) {
            const std::size_t q = std::size_t(qy) * w + qx;
            const auto& [luma, r, g, b] = img.lrgb[q];
            sums[0] += luma, sums[1] += luma * luma;
            sums[2] += r, sums[3] += g, sums[4] += b;
        }
    }
    const float inv = 1.0f / float(windowCount(x, w) * windowCount(y, h));
    const float mean = sums[0] * inv;
    return {mean, std::sqrt(std::max(0.0f, sums[1] * inv - mean * mean)), sums[2] * inv,
            sums[3] * inv, sums[4] * inv};
}

ReferencePatches referencePatches(const AnalysisImage& img) {
    const int w = img.width, h = img.height;
    const std::size_t n = std::size_t(w) * h;
    std::vector<float> planes[5], rows, sum;  // luma, luma², r, g, b
    for (auto& plane : planes) plane.resize(n);
    for (std::size_t p = 0; p < n; ++p) {
        const auto& [luma, r, g, b] = img.lrgb[p];
        planes[0][p] = luma, planes[1][p] = luma * luma;
        planes[2][p] = r, planes[3][p] = g, planes[4][p] = b;
    }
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
    mean(planes[0], out.mean_luma);
    mean(planes[1], out.sigma_luma);
    for (std::size_t p = 0; p < n; ++p) {
        const float m = out.mean_luma[p];
        out.sigma_luma[p] = std::sqrt(std::max(0.0f, out.sigma_luma[p] - m * m));
    }
    mean(planes[2], out.mean_r);
    mean(planes[3], out.mean_g);
    mean(planes[4], out.mean_b);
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
        const auto& q = img->lrgb;
        for (int c = 0; c < 4; ++c) {
            out[c] = (1 - ay) * ((1 - ax) * q[p00][c] + ax * q[p01][c]) +
                     ay * ((1 - ax) * q[p10][c] + ax * q[p11][c]);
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
float patchCost(float seen, const float* sums, const PatchStats& ref) {
    const float inv = 1.0f / seen;
    const float mean_w = sums[0] * inv;
    const float var_w = std::max(0.0f, sums[1] * inv - mean_w * mean_w);
    const float mean_r = ref.mean_luma, sigma_r = ref.sigma_luma;
    const float cov = sums[2] * inv - mean_r * mean_w;
    const float zncc = var_w > kVarianceFloor && sigma_r > 0
                           ? std::clamp(cov / (sigma_r * std::sqrt(var_w)), -1.0f, 1.0f)
                           : 0.0f;
    const float colour =
        (std::abs(sums[3] * inv - ref.mean_r) + std::abs(sums[4] * inv - ref.mean_g) +
         std::abs(sums[5] * inv - ref.mean_b)) /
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

// The geometry of a pixel's sweep: its ray (the point at depth value 1) and the range of
// inverse depths, from near_factor × its own depth to the far range (0: not swept).
struct SweepPoint {
    Vec3f ray;
    float inverse_near = 0, inverse_own = 0;
};

SweepPoint sweepPointOf(const View& view, int x, int y, const AnalysisSettings& settings,
                        float inverse_far) {
    SweepPoint point;
    point.ray = view.camera().unprojectCamera({x + 0.5, y + 0.5}, 1.0).cast<float>();
    const float z = view.depth.at(x, y);
    if (!isValidDepth(z)) return point;
    const float near = 1.0f / (float(settings.near_factor) * z);
    if (!(near > inverse_far)) return point;
    point.inverse_near = near;
    point.inverse_own = 1.0f / z;
    return point;
}

// The inverse depth at sweep position s in [0, 1] along a pixel's sweep; 0 where it is not
// swept.
float inverseAlong(const SweepPoint& point, float inverse_far, float s) {
    return point.inverse_near > 0 ? point.inverse_near + (inverse_far - point.inverse_near) * s
                                  : 0.0f;
}

// The sweep geometry of every pixel of a camera.
std::vector<SweepPoint> sweepPoints(const View& view, const AnalysisSettings& settings,
                                    float inverse_far) {
    const Camera& cam = view.camera();
    std::vector<SweepPoint> points(std::size_t(cam.width) * cam.height);
    for (int y = 0; y < cam.height; ++y) {
        for (int x = 0; x < cam.width; ++x) {
            points[std::size_t(y) * cam.width + x] =
                sweepPointOf(view, x, y, settings, inverse_far);
        }
    }
    return points;
}

// Every neighbour's patch costs at a list of pixels for per-pixel inverse depths (0: not
// judged), into costs[j · pixels.size() + i].
class PatchCoster {
  public:
    PatchCoster(const AnalysisImage& ref_img, const ReferencePatches& ref,
                const std::vector<SweepPoint>& points)
        : m_img(ref_img), m_ref(ref), m_points(points) {
        const std::size_t n = std::size_t(ref_img.width) * ref_img.height;
        m_terms.resize(n);
        m_sums.resize(n);
    }

    // `inverse` must be set wherever a wanted pixel's patch reaches.
    void costs(const std::vector<Neighbour>& neighbours, const std::vector<float>& inverse,
               const std::vector<std::uint32_t>& wanted, std::vector<float>& out) {
        const int w = m_img.width, h = m_img.height;
        out.assign(wanted.size() * neighbours.size(), kNotJudged);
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
        if (last < 0 || wanted.empty()) return;
        const int band_lo = std::max(0, first - kPatchRadius);
        const int band_hi = std::min(h, last + kPatchRadius + 1);
        const std::size_t offset = std::size_t(band_lo) * w;
        const std::size_t band_n = std::size_t(band_hi - band_lo) * w;
        // Box sums cost a few operations per plane and pixel of the band; summing a wanted
        // pixel's patch directly, 25 per plane: the sweep's few candidates go the second way.
        const bool direct = wanted.size() * 25 < band_n * 4;
        for (std::size_t j = 0; j < neighbours.size(); ++j) {
            warp(neighbours[j], inverse, offset, band_n);
            float* dst = &out[j * wanted.size()];
            if (direct) {
                sumPatches(inverse, offset, band_lo, band_hi, wanted, dst);
            } else {
                boxSum(m_terms, m_sums, w, band_hi - band_lo, m_rows);
                for (std::size_t k = 0; k < wanted.size(); ++k) {
                    const std::size_t p = wanted[k], i = p - offset;
                    const int x = int(p % std::size_t(w)), y = int(p / std::size_t(w));
                    dst[k] = judged(m_sums[i], inverse[p] > 0 && m_terms[i].v[0] > 0, x, y, p);
                }
            }
        }
    }

  private:
    // The band's points warped into a neighbour: what each adds to the sums of its patches.
    void warp(const Neighbour& nb, const std::vector<float>& inverse, std::size_t offset,
              std::size_t band_n) {
        for (std::size_t i = 0; i < band_n; ++i) {
            const std::size_t p = offset + i;
            float u, v, s[4];
            PatchTerms& t = m_terms[i];
            if (!(inverse[p] > 0 && nb.project(m_points[p].ray, inverse[p], u, v))) {
                t = PatchTerms();
                continue;
            }
            nb.sample(u, v, s);
            t.v[0] = 1;
            t.v[1] = s[0];
            t.v[2] = s[0] * s[0];
            t.v[3] = s[0] * m_img.lrgb[p][0];
            t.v[4] = s[1];
            t.v[5] = s[2];
            t.v[6] = s[3];
        }
    }

    // The wanted pixels' patch sums, each over its own window.
    void sumPatches(const std::vector<float>& inverse, std::size_t offset, int band_lo, int band_hi,
                    const std::vector<std::uint32_t>& wanted, float* dst) const {
        const int w = m_img.width;
        for (std::size_t k = 0; k < wanted.size(); ++k) {
            const std::size_t p = wanted[k];
            const int x = int(p % std::size_t(w)), y = int(p / std::size_t(w));
            PatchTerms sums;
            const int x0 = std::max(0, x - kPatchRadius), x1 = std::min(w - 1, x + kPatchRadius);
            const int y0 = std::max(band_lo, y - kPatchRadius);
            const int y1 = std::min(band_hi - 1, y + kPatchRadius);
            for (int qy = y0; qy <= y1; ++qy) {
                for (int qx = x0; qx <= x1; ++qx) {
                    sums += m_terms[std::size_t(qy) * w + qx - offset];
                }
            }
            dst[k] = judged(sums, inverse[p] > 0 && m_terms[p - offset].v[0] > 0, x, y, p);
        }
    }

    // A pixel's cost from its patch sums, if the neighbour sees its centre and enough of it.
    float judged(const PatchTerms& sums, bool centre_seen, int x, int y, std::size_t p) const {
        const float window = float(windowCount(x, m_img.width) * windowCount(y, m_img.height));
        if (!centre_seen || sums.v[0] < kMinCoverage * window) return kNotJudged;
        return patchCost(sums.v[0], sums.v + 1, m_ref.at(p));
    }

    const AnalysisImage& m_img;
    const ReferencePatches& m_ref;
    const std::vector<SweepPoint>& m_points;
    std::vector<PatchTerms> m_terms, m_sums, m_rows;
};

}  // namespace

AnalysisImage analysisImageOf(const View& view) {
    const Image& c = view.color;
    AnalysisImage img;
    img.width = c.width, img.height = c.height;
    const std::size_t n = c.pixelCount();
    img.lrgb.resize(n);
    for (std::size_t p = 0; p < n; ++p) {
        const float r = linearToSrgb(std::clamp(c.pixels[3 * p], 0.0f, 1.0f));
        const float g = linearToSrgb(std::clamp(c.pixels[3 * p + 1], 0.0f, 1.0f));
        const float b = linearToSrgb(std::clamp(c.pixels[3 * p + 2], 0.0f, 1.0f));
        img.lrgb[p] = {0.2126f * r + 0.7152f * g + 0.0722f * b, r, g, b};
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
                        const AnalysisSettings& settings, double sweep_far) {
    const AnalysisImage& img = images[ref];
    const std::size_t n = std::size_t(img.width) * img.height;
    const ReferencePatches patches = referencePatches(img);
    const float inverse_far = float(1.0 / sweep_far);
    const std::vector<SweepPoint> points =
        sweepPoints(light_field.views[ref], settings, inverse_far);
    const std::vector<Neighbour> neighbours = neighboursOf(light_field, images, ref, neighbour_ids);
    const int count = int(neighbours.size());

    SweepEvidence ev;
    ev.width = img.width, ev.height = img.height;
    ev.texture = patches.sigma_luma;
    ev.own_cost.assign(n, kNotJudged);
    ev.best_cost.assign(n, kNotJudged);
    ev.best_depth.assign(n, 0.0f);
    if (count < kMinSeeing) return ev;

    PatchCoster coster(img, patches, points);
    std::vector<float> costs, scratch(count);
    // The aggregated cost of the k-th of the `wanted` pixels the costs were computed at.
    const auto aggregated = [&](const std::vector<std::uint32_t>& wanted, std::size_t k) {
        for (int j = 0; j < count; ++j) scratch[j] = costs[std::size_t(j) * wanted.size() + k];
        return aggregate(scratch.data(), count);
    };
    const auto pixelsWhere = [&](auto&& keep) {
        std::vector<std::uint32_t> pixels;
        for (std::size_t p = 0; p < n; ++p) {
            if (keep(p)) pixels.push_back(std::uint32_t(p));
        }
        return pixels;
    };
    std::vector<float> inverse(n);
    for (std::size_t p = 0; p < n; ++p) inverse[p] = points[p].inverse_own;
    const std::vector<std::uint32_t> judged =
        pixelsWhere([&](std::size_t p) { return inverse[p] > 0; });
    coster.costs(neighbours, inverse, judged, costs);
    for (std::size_t k = 0; k < judged.size(); ++k) ev.own_cost[judged[k]] = aggregated(judged, k);

    // Only pixels that could become seeds are swept: textured, judged, and with an own-depth
    // cost above the gain a seed needs (costs are never negative), which leaves out most of a
    // Lambertian scene. Their patches reach 2 pixels further.
    const int w = img.width, h = img.height;
    std::vector<std::uint8_t> swept(n, 0), reached(n, 0);
    for (std::size_t p = 0; p < n; ++p) {
        swept[p] = points[p].inverse_near > 0 && ev.texture[p] >= float(settings.min_texture) &&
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
    const std::vector<std::uint32_t> swept_pixels =
        pixelsWhere([&](std::size_t p) { return swept[p] != 0; });
    if (swept_pixels.empty()) return ev;

    std::vector<int> best_step(n, -1);
    const int steps = std::max(2, settings.depth_steps);
    for (int k = 0; k < steps; ++k) {
        const float s = float(k) / float(steps - 1);
        for (std::size_t p = 0; p < n; ++p) {
            inverse[p] = reached[p] ? inverseAlong(points[p], inverse_far, s) : 0.0f;
        }
        coster.costs(neighbours, inverse, swept_pixels, costs);
        for (std::size_t i = 0; i < swept_pixels.size(); ++i) {
            const std::uint32_t p = swept_pixels[i];
            const float cost = aggregated(swept_pixels, i);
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
    const std::vector<std::uint32_t> refined =
        pixelsWhere([&](std::size_t p) { return swept[p] && best_step[p] >= 0; });
    std::vector<float> half_costs[2];
    for (int side = 0; side < 2; ++side) {
        const float shift = (side == 0 ? -0.5f : 0.5f) * step;
        for (std::size_t p = 0; p < n; ++p) {
            inverse[p] = position[p] >= 0
                             ? inverseAlong(points[p], inverse_far,
                                            std::clamp(position[p] + shift, 0.0f, 1.0f))
                             : 0.0f;
        }
        coster.costs(neighbours, inverse, refined, costs);
        half_costs[side].assign(n, kNotJudged);
        for (std::size_t k = 0; k < refined.size(); ++k) {
            half_costs[side][refined[k]] = aggregated(refined, k);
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
        ev.best_depth[p] = 1.0f / inverseAlong(points[p], inverse_far, s);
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
                         const AnalysisSettings& settings, int stride, double sweep_far) {
    const AnalysisImage& img = images[ref];
    const View& view = light_field.views[ref];
    const int w = img.width, h = img.height;
    const float inverse_far = float(1.0 / sweep_far);
    const std::vector<Neighbour> neighbours = neighboursOf(light_field, images, ref, neighbour_ids);
    const int count = int(neighbours.size());
    if (count < kMinSeeing) return 0;

    // The sample pixel's patch: its pixels inside the image and their sweep geometry (the
    // screening looks at a few pixels, so nothing is computed for the whole image).
    constexpr int kSide = 2 * kPatchRadius + 1;
    std::array<SweepPoint, kSide * kSide> window;
    std::array<std::size_t, kSide * kSide> window_pixel;
    int inside = 0, centre_slot = 0;
    PatchStats stats{};

    // One patch cost, every window pixel warped at its own sweep parameterisation.
    const auto patchCostAt = [&](const Neighbour& nb, auto&& inverse_of) {
        float sums[7] = {0, 0, 0, 0, 0, 0, 0};
        bool centre = false;
        for (int k = 0; k < inside; ++k) {
            const float inv = inverse_of(window[k]);
            float u, v, s[4];
            if (!(inv > 0) || !nb.project(window[k].ray, inv, u, v)) continue;
            centre = centre || k == centre_slot;
            nb.sample(u, v, s);
            const float luma = img.lrgb[window_pixel[k]][0];
            sums[0] += 1, sums[1] += s[0], sums[2] += s[0] * s[0];
            sums[3] += s[0] * luma, sums[4] += s[1], sums[5] += s[2], sums[6] += s[3];
        }
        if (!centre || sums[0] < kMinCoverage * float(inside)) return kNotJudged;
        return patchCost(sums[0], sums + 1, stats);
    };

    const int steps = std::max(2, settings.depth_steps / 3);
    std::vector<float> scratch(count);
    int sampled = 0, seeds = 0;
    for (int y = stride / 2; y < h; y += stride) {
        for (int x = stride / 2; x < w; x += stride) {
            const SweepPoint centre = sweepPointOf(view, x, y, settings, inverse_far);
            if (!(centre.inverse_near > 0)) continue;
            stats = patchStatsAt(img, x, y);
            if (stats.sigma_luma < settings.min_texture) continue;
            ++sampled;
            inside = 0;
            for (int qy = y - kPatchRadius; qy <= y + kPatchRadius; ++qy) {
                for (int qx = x - kPatchRadius; qx <= x + kPatchRadius; ++qx) {
                    if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
                    if (qx == x && qy == y) centre_slot = inside;
                    window_pixel[inside] = std::size_t(qy) * w + qx;
                    window[inside++] = qx == x && qy == y
                                           ? centre
                                           : sweepPointOf(view, qx, qy, settings, inverse_far);
                }
            }
            for (int j = 0; j < count; ++j) {
                scratch[j] =
                    patchCostAt(neighbours[j], [](const SweepPoint& q) { return q.inverse_own; });
            }
            const float own = aggregate(scratch.data(), count);
            if (!(own < kNotJudged) || own < float(settings.min_cost_gain)) continue;
            float best = kNotJudged, best_inverse = 0;
            for (int k = 0; k < steps; ++k) {
                const float s = float(k) / float(steps - 1);
                const auto at = [&](const SweepPoint& q) {
                    return inverseAlong(q, inverse_far, s);
                };
                for (int j = 0; j < count; ++j) scratch[j] = patchCostAt(neighbours[j], at);
                const float cost = aggregate(scratch.data(), count);
                if (cost < best) best = cost, best_inverse = at(centre);
            }
            const float own_depth = view.depth.at(x, y);
            if (best < float(settings.max_best_cost) &&
                own - best > float(settings.min_cost_gain) &&
                1.0f / best_inverse > float(settings.min_depth_ratio) * own_depth)
                ++seeds;
        }
    }
    return sampled ? double(seeds) / sampled : 0.0;
}

}  // namespace odibr::vd
