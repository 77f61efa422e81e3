#include "warp/forward_warper.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <memory>

#include "odibr/depth_codec.h"
#include "odibr/error.h"
#include "odibr/interrupt.h"

namespace odibr {

namespace {

// Fixed-point accumulation: integer sums are exact and order-independent.
constexpr double kFixedScale = 4294967296.0;  // 2^32
constexpr float kMaxColor = 65504.0f;         // keeps sums far from int64 overflow

std::int64_t fixed(double v) {
    return std::int64_t(std::llround(v * kFixedScale));
}

// Depth is summed relative to the pixel's nearest depth (a ratio within the z-band, at least
// 1), so that the sum stays far from overflow whatever the depth.
struct Accumulator {
    std::atomic<std::int64_t> w{0}, r{0}, g{0}, b{0}, z{0}, f{0};

    void add(double weight, const float* rgb, float depth, float nearest, float flag) {
        w.fetch_add(fixed(weight), std::memory_order_relaxed);
        r.fetch_add(fixed(weight * std::min(rgb[0], kMaxColor)), std::memory_order_relaxed);
        g.fetch_add(fixed(weight * std::min(rgb[1], kMaxColor)), std::memory_order_relaxed);
        b.fetch_add(fixed(weight * std::min(rgb[2], kMaxColor)), std::memory_order_relaxed);
        z.fetch_add(fixed(weight * (double(depth) / double(nearest))), std::memory_order_relaxed);
        if (flag > 0) f.fetch_add(fixed(weight * flag), std::memory_order_relaxed);
    }
};

// Positive floats order like their bit patterns, so an atomic integer min is a float min.
void atomicMin(std::atomic<std::uint32_t>& slot, float value) {
    std::uint32_t bits;
    std::memcpy(&bits, &value, sizeof bits);
    std::uint32_t current = slot.load(std::memory_order_relaxed);
    while (bits < current &&
           !slot.compare_exchange_weak(current, bits, std::memory_order_relaxed)) {
    }
}

float asFloat(std::uint32_t bits) {
    float f;
    std::memcpy(&f, &bits, sizeof f);
    return f;
}

// One input camera expressed in the virtual camera's frame.
struct SourceCamera {
    const View* view;
    Eigen::Matrix3d view_from_input;  // rotation input camera frame → virtual camera frame
    Vec3d input_in_view;              // input centre in the virtual camera frame
    Vec3d view_in_input;              // virtual centre in the input camera frame
};

enum SplatClass { kNearestClass = 0, kNeighbourClass = 1 };

class Splatter {
  public:
    Splatter(const Camera& view, Rounding rounding) : m_view(view), m_rounding(rounding) {}

    // Calls emit(pixel_index, splat_class, kernel_weight) for every pixel the projection at
    // px covers.
    template <typename Emit>
    void forEachTarget(const Vec2d& px, Emit&& emit) const {
        const int w = m_view.width, h = m_view.height;
        // Points just in front of the view's image plane project arbitrarily far (beyond any
        // int); nothing outside the image and its one-pixel rim is splatted.
        if (!(px.x() > -1 && px.y() > -1 && px.x() < w + 1 && px.y() < h + 1)) return;
        const int nx = int(std::floor(px.x())), ny = int(std::floor(px.y()));
        const auto tent = [&](int x, int y) {
            return std::max(0.0, 1.0 - std::abs(px.x() - (x + 0.5))) *
                   std::max(0.0, 1.0 - std::abs(px.y() - (y + 0.5)));
        };
        if (m_rounding != Rounding::Four && nx >= 0 && ny >= 0 && nx < w && ny < h) {
            emit(std::size_t(ny) * w + nx, kNearestClass,
                 m_rounding == Rounding::Nearest ? 1.0 : tent(nx, ny));
        }
        if (m_rounding == Rounding::Nearest) return;
        const int x0 = int(std::floor(px.x() - 0.5)), y0 = int(std::floor(px.y() - 0.5));
        const SplatClass neighbour = m_rounding == Rounding::Four ? kNearestClass : kNeighbourClass;
        for (int dy = 0; dy < 2; ++dy) {
            const int y = y0 + dy;
            if (y < 0 || y >= h) continue;
            for (int dx = 0; dx < 2; ++dx) {
                int x = x0 + dx;
                if (m_view.hasFullLongitude()) x = (x + w) % w;  // across the ±180° seam
                if (x < 0 || x >= w) continue;
                if (m_rounding == Rounding::Hybrid && x == nx && y == ny) continue;
                emit(std::size_t(y) * w + x, neighbour, tent(x0 + dx, y));
            }
        }
    }

  private:
    const Camera& m_view;
    Rounding m_rounding;
};

}  // namespace

ForwardWarper::ForwardWarper(std::shared_ptr<const LightField> light_field, BlendSettings blend,
                             Rounding rounding)
    : m_light_field(std::move(light_field)),
      m_cameras(m_light_field->cameras()),
      m_blend(blend),
      m_rounding(rounding) {}

Film ForwardWarper::render(const Camera& view) const {
    const std::vector<int> active =
        camerasWithinWindow(viewCone(view), m_cameras, m_blend.window.radius);
    std::vector<SourceCamera> sources;
    for (int i : active) {
        const Camera& in = m_cameras[i];
        sources.push_back({&m_light_field->views[i], view.R_wc.transpose() * in.R_wc,
                           view.toCamera(in.C), in.toCamera(view.C)});
    }
    // Rows of all active cameras, flattened, are the unit of parallel work.
    std::vector<std::pair<int, int>> rows;
    for (int s = 0; s < int(sources.size()); ++s) {
        for (int y = 0; y < sources[s].view->camera().height; ++y) rows.emplace_back(s, y);
    }

    const std::size_t pixel_count = std::size_t(view.width) * view.height;
    const float infinity = std::numeric_limits<float>::infinity();
    std::uint32_t infinity_bits;
    std::memcpy(&infinity_bits, &infinity, sizeof infinity_bits);
    // Per pixel and splat class: the nearest depth, then the accumulated band behind it.
    auto front = std::make_unique<std::atomic<std::uint32_t>[]>(pixel_count * 2);
    for (std::size_t i = 0; i < pixel_count * 2; ++i) front[i].store(infinity_bits);
    auto accumulators = std::make_unique<Accumulator[]>(pixel_count * 2);

    const Splatter splatter(view, m_rounding);
    const DiskWindow window = m_blend.window;

    // Visits every sample of a row: its target pixel position, depth in the view, weight and
    // colour. Both passes use it, so they see exactly the same samples.
    const auto forEachSample = [&](int s, int y, auto&& visit) {
        const SourceCamera& src = sources[s];
        const Camera& in = src.view->camera();
        const float* depth_row = src.view->depth.row(y);
        const float* color_row = src.view->color.row(y);
        const float* flag_row = src.view->flag.empty() ? nullptr : src.view->flag.row(y);
        const Vec3d disk_centre = Vec3d::Zero();
        const Vec3d disk_axis = in.R_wc.transpose() * in.windowAxis();
        for (int x = 0; x < in.width; ++x) {
            const float z = depth_row[x];
            if (!isValidDepth(z)) continue;  // 0 from the loader; NaN, Inf and the like in memory
            const Vec3d p_in = in.unprojectCamera({x + 0.5, y + 0.5}, z);
            const double window_weight = window.weight(
                src.view_in_input, Vec3d(p_in - src.view_in_input), disk_centre, disk_axis);
            if (!(window_weight > 0)) continue;
            const Vec3d p_view = src.view_from_input * p_in + src.input_in_view;
            const auto px = view.projectCamera(p_view);
            if (!px) continue;
            // The pixels' footprints at the point, for the detail factor.
            const double footprint =
                (p_view.norm() * std::sqrt(view.pixelSolidAngle(*px))) /
                (p_in.norm() * std::sqrt(in.pixelSolidAngle({x + 0.5, y + 0.5})));
            // A splatted pixel is its own colour sample, so it counts as clean: with the edge
            // confidence of pixels that touch a depth edge the baseline lost 0.09-0.17 dB
            // psnr_valid (data/classroom_front, classroom_ico42_256). Colour and depth weights
            // are then equal.
            const double weight = sampleWeights(window_weight, footprint, 1.0).depth;
            visit(*px, float(view.depthOf(p_view)), weight, color_row + 3 * x,
                  flag_row ? flag_row[x] : 0.0f);
        }
    };
    const auto forEachRow = [&](auto&& per_row) {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows.size(), 4),
                          [&](const tbb::blocked_range<std::size_t>& range) {
                              throwIfInterrupted();
                              for (std::size_t r = range.begin(); r < range.end(); ++r) {
                                  per_row(rows[r].first, rows[r].second);
                              }
                          });
    };

    // Pass 1: the nearest depth landing on each pixel, per class.
    forEachRow([&](int s, int y) {
        forEachSample(s, y, [&](const Vec2d& px, float z, double, const float*, float) {
            splatter.forEachTarget(px, [&](std::size_t p, int splat_class, double) {
                atomicMin(front[2 * p + splat_class], z);
            });
        });
    });
    // Pass 2: accumulate what lies within the z-band of that nearest depth.
    forEachRow([&](int s, int y) {
        forEachSample(s, y, [&](const Vec2d& px, float z, double w, const float* rgb, float flag) {
            splatter.forEachTarget(px, [&](std::size_t p, int splat_class, double kernel) {
                const std::size_t slot = 2 * p + splat_class;
                const float nearest = asFloat(front[slot].load(std::memory_order_relaxed));
                if (withinZBand(z, nearest, m_blend.zband)) {
                    accumulators[slot].add(w * kernel, rgb, z, nearest, flag);
                }
            });
        });
    });

    Film film(view.width, view.height);
    const bool has_flags = std::any_of(sources.begin(), sources.end(),
                                       [](const SourceCamera& c) { return !c.view->flag.empty(); });
    if (has_flags) film.flag = Image(view.width, view.height, 1);
    tbb::parallel_for(std::size_t(0), pixel_count, [&](std::size_t p) {
        std::size_t slot = 2 * p;
        // No nearest splat kept: the neighbours fill in.
        if (accumulators[slot].w.load() == 0) ++slot;
        const Accumulator* acc = &accumulators[slot];
        const std::int64_t w = acc->w.load();
        if (w == 0) {
            film.holes[p] = 1;
            return;
        }
        const double inv = 1.0 / double(w);
        film.rgb.pixels[3 * p + 0] = float(double(acc->r.load()) * inv);
        film.rgb.pixels[3 * p + 1] = float(double(acc->g.load()) * inv);
        film.rgb.pixels[3 * p + 2] = float(double(acc->b.load()) * inv);
        film.depth.pixels[p] = float(double(acc->z.load()) * inv * asFloat(front[slot].load()));
        film.weight.pixels[p] = float(double(w) / kFixedScale);
        if (has_flags) film.flag.pixels[p] = float(double(acc->f.load()) * inv);
    });
    return film;
}

}  // namespace odibr
