// The ray renderer's sampling stage: the colour each camera gives its kept hits, looked up camera
// by camera over a tile's rays (bicubic or bilinear over the pixels on the hit surfel's surface,
// so that colour never bleeds across depth edges), and the blend of each ray.

#include <algorithm>
#include <cmath>
#include <limits>

#include "ray/ray_renderer_impl.h"

namespace odibr {

using namespace ray;

namespace {

// Catmull-Rom weights of the samples at offsets −1, 0, 1, 2 for a fraction t in [0, 1).
void catmullRom(double t, double* w) {
    const double t2 = t * t, t3 = t2 * t;
    w[0] = 0.5 * (-t3 + 2 * t2 - t);
    w[1] = 0.5 * (3 * t3 - 5 * t2 + 2);
    w[2] = 0.5 * (-3 * t3 + 4 * t2 + t);
    w[3] = 0.5 * (t3 - t2);
}

// Bilinear sample of a one-channel image at a continuous pixel position, clamped to its
// borders.
float bilinearClamped(const Image& image, const Vec2d& px) {
    const double fx = std::clamp(px.x() - 0.5, 0.0, double(image.width - 1));
    const double fy = std::clamp(px.y() - 0.5, 0.0, double(image.height - 1));
    const int x0 = int(fx), y0 = int(fy);
    const int x1 = std::min(x0 + 1, image.width - 1), y1 = std::min(y0 + 1, image.height - 1);
    const double ax = fx - x0, ay = fy - y0;
    return float((1 - ay) * ((1 - ax) * image.at(x0, y0) + ax * image.at(x1, y0)) +
                 ay * ((1 - ax) * image.at(x0, y1) + ax * image.at(x1, y1)));
}

struct SurfaceSample {
    float rgb[3];
    double depth;      // the view's depth-map value, interpolated in inverse depth
    bool complete;     // every bilinear neighbour of non-zero weight took part
    float confidence;  // bilinear share of pixels untouched by depth edges
};

// Bicubic colour and bilinear inverse depth at fraction (ax, ay) past pixel (x0, y0) of a view
// whose 4 × 4 neighbourhood is one smooth surface.
void sampleSmoothBlock(const View& view, int x0, int y0, double ax, double ay, SurfaceSample& out) {
    double wx[4], wy[4];
    catmullRom(ax, wx);
    catmullRom(ay, wy);
    double sum[3] = {0, 0, 0};
    for (int j = 0; j < 4; ++j) {
        const float* row = &view.color.pixels[view.color.index(x0 - 1, y0 - 1 + j)];
        double line[3] = {0, 0, 0};
        for (int i = 0; i < 4; ++i) {
            for (int k = 0; k < 3; ++k) line[k] += wx[i] * row[3 * i + k];
        }
        for (int k = 0; k < 3; ++k) sum[k] += wy[j] * line[k];
    }
    for (int k = 0; k < 3; ++k) out.rgb[k] = float(std::max(0.0, sum[k]));
    const Image& d = view.depth;
    const double inverse = (1 - ay) * ((1 - ax) / d.at(x0, y0) + ax / d.at(x0 + 1, y0)) +
                           ay * ((1 - ax) / d.at(x0, y0 + 1) + ax / d.at(x0 + 1, y0 + 1));
    out.depth = 1 / inverse;
    out.complete = true;
    out.confidence = 1;
}

// Colour and depth of an input view at a continuous pixel, from the pixels that lie on the
// plane of the hit surfel: bicubic (Catmull-Rom) when all 4 × 4 neighbours do, else bilinear
// over those of the 2 × 2 that do; false when none does. Pixels touched by a depth edge mix
// both sides' colours, hence the confidence. `surfel` is the hit one of the view's surfels.
bool sampleOnSurface(const View& view, const SurfelSet& surfels, unsigned surfel, const Vec2d& px,
                     float edge_threshold, SurfaceSample& out) {
    const Camera& cam = view.camera();
    const std::vector<std::uint8_t>& flags = surfels.pixel_flags;
    const std::uint32_t own_pixel = surfels.pixel(surfel);
    // A hit far out on a wide disc may project arbitrarily far (beyond any int) from the image.
    if (!(px.x() > -2 && px.y() > -2 && px.x() < cam.width + 2 && px.y() < cam.height + 2)) {
        return false;
    }
    const double fx = px.x() - 0.5, fy = px.y() - 0.5;
    const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
    const double ax = fx - x0, ay = fy - y0;
    // A surfel within a smooth block lies on the block's surface: no depth needs checking.
    const int own_x = int(own_pixel % std::uint32_t(cam.width));
    const int own_y = int(own_pixel / std::uint32_t(cam.width));
    if (x0 >= 0 && y0 >= 0 && x0 < cam.width && y0 < cam.height &&
        (flags[std::size_t(y0) * cam.width + x0] & kSmoothBlock) && own_x >= x0 - 1 &&
        own_x <= x0 + 2 && own_y >= y0 - 1 && own_y <= y0 + 2) {
        sampleSmoothBlock(view, x0, y0, ax, ay, out);
        return true;
    }
    const Vec3d plane_point = cam.toCamera(surfels.centre(surfel).cast<double>() + surfels.origin);
    const Vec3d plane_normal = cam.R_wc.transpose() * surfels.normal(surfel).cast<double>();
    const double plane = plane_point.dot(plane_normal);
    const float own_depth = float(cam.depthOf(plane_point));
    // Which of the 4 × 4 pixels around (x0, y0) lie on the surfel's plane: the inner 2 × 2
    // first, the outer ring only where the bicubic may use it (all of the inner ones on).
    bool on[4][4] = {};
    int x_of[4];
    for (int i = 0; i < 4; ++i) {
        int x = x0 - 1 + i;
        if (cam.hasFullLongitude()) x = (x + cam.width) % cam.width;
        x_of[i] = x;
    }
    const auto onPlane = [&](int i, int j) {
        const int x = x_of[i], y = y0 - 1 + j;
        if (x < 0 || y < 0 || x >= cam.width || y >= cam.height) return false;
        // Either a small jump from the surfel's own depth or, on a slanted surface, the depth
        // its plane predicts along this pixel's ray says whether the pixel is on the surfel's
        // surface (the first is cheaper and robust to noisy normals).
        const float z = view.depth.at(x, y);
        if (!(z > 0)) return false;
        if (sameSurface(z, own_depth, edge_threshold)) return true;
        const double predicted = depthOnPlane(cam, x, y, plane_normal, plane);
        return predicted > 0 && sameSurface(z, float(predicted), edge_threshold);
    };
    bool all_on = true;
    for (int j = 1; j <= 2; ++j) {
        for (int i = 1; i <= 2; ++i) {
            on[j][i] = onPlane(i, j);
            all_on = all_on && on[j][i];
        }
    }
    for (int j = 0; j < 4 && all_on; ++j) {
        for (int i = 0; i < 4 && all_on; ++i) {
            if (i >= 1 && i <= 2 && j >= 1 && j <= 2) continue;
            on[j][i] = onPlane(i, j);
            all_on = on[j][i];
        }
    }
    double wx[4] = {0, 1 - ax, ax, 0}, wy[4] = {0, 1 - ay, ay, 0};
    if (all_on) {
        catmullRom(ax, wx);
        catmullRom(ay, wy);
    }
    double sum[3] = {0, 0, 0}, inverse_depth = 0, total = 0, clean = 0, bilinear_total = 0;
    for (int j = 0; j < 4; ++j) {
        for (int i = 0; i < 4; ++i) {
            if (!on[j][i]) continue;
            const int y = y0 - 1 + j;
            const double w = wx[i] * wy[j];
            const float* c = &view.color.pixels[view.color.index(x_of[i], y)];
            for (int k = 0; k < 3; ++k) sum[k] += w * c[k];
            total += w;
            if ((i == 1 || i == 2) && (j == 1 || j == 2)) {
                const double b = (i == 2 ? ax : 1 - ax) * (j == 2 ? ay : 1 - ay);
                // Inverse depth is affine across a plane's image, so bilinear is exact there.
                inverse_depth += b / view.depth.at(x_of[i], y);
                bilinear_total += b;
                if (!(flags[std::size_t(y) * cam.width + x_of[i]] & kEdgePixel)) clean += b;
            }
        }
    }
    if (!(total > 0) || !(bilinear_total > 0)) return false;
    for (int k = 0; k < 3; ++k) out.rgb[k] = float(std::max(0.0, sum[k] / total));
    out.depth = bilinear_total / inverse_depth;
    out.confidence = float(clean / bilinear_total);
    const auto negligible = [](double weight) { return weight < 1e-6; };
    out.complete = (on[1][1] || negligible((1 - ax) * (1 - ay))) &&
                   (on[1][2] || negligible(ax * (1 - ay))) &&
                   (on[2][1] || negligible((1 - ax) * ay)) && (on[2][2] || negligible(ax * ay));
    return true;
}

// The t at which o + t·dir (camera frame) has the given depth-map value.
double alongRayAtDepth(const Camera& cam, const Vec3d& o, const Vec3d& dir, double depth) {
    if (cam.projection == Projection::Perspective) {
        return std::abs(dir.z()) < 1e-12 ? std::numeric_limits<double>::quiet_NaN()
                                         : (depth - o.z()) / dir.z();
    }
    // |o + t·dir| = depth with |dir| = 1: the far root (the ray leaves the sphere there).
    const double b = o.dot(dir), c = o.squaredNorm() - depth * depth;
    const double disc = b * b - c;
    return disc < 0 ? std::numeric_limits<double>::quiet_NaN() : -b + std::sqrt(disc);
}

}  // namespace

void RayRenderer::Impl::shadeRays(const ViewContext& ctx, const TileCameras& tile,
                                  TraceCounts& counts, const std::vector<TileRay>& rays,
                                  bool own_hits, std::vector<Shaded>& out) const {
    thread_local TileWork work;
    findHits(ctx, tile, counts, rays, own_hits, work);
    // Camera by camera: the colour sample and the weights of every kept hit. Without sampling
    // (traceOnly) a hit weighs its window weight alone.
    for (std::uint32_t index = 0; index < work.cameras.size(); ++index) {
        const RayCamera& e = work.cameras[index];
        if (e.state == RayCamera::kHit) work.by_slot[e.a.slot].push_back(index);
    }
    for (const int slot : tile.slots) {
        for (const std::uint32_t index : work.by_slot[slot]) {
            RayCamera& e = work.cameras[index];
            if (!ctx.sample) {
                e.rgb[0] = e.rgb[1] = e.rgb[2] = e.flag = 0;
                e.w = {e.a.weight, e.a.weight};
                continue;
            }
            e.flag = 0;
            const float confidence = sampleHit(ctx, e.hit, work.rays[e.ray].d, e.rgb, &e.flag);
            e.w = weightsOf(ctx, e.hit, work.rays[e.ray].d, rays[e.ray].pixel_angle, confidence);
        }
        work.by_slot[slot].clear();
    }
    // Ray by ray: the blend, summed in the ray's camera order (heaviest first), so that it
    // does not depend on the order the cameras were looked up in.
    const bool planar = ctx.view.projection == Projection::Perspective;
    out.assign(rays.size(), Shaded());
    for (std::size_t i = 0; i < rays.size(); ++i) {
        const RayState& ray = work.rays[i];
        double sum[3] = {0, 0, 0}, flag_sum = 0, t_sum = 0, w_sum = 0, colour_sum = 0;
        std::size_t hits = 0;
        for (std::uint32_t k = 0; k < ray.count; ++k) {
            const RayCamera& e = work.cameras[ray.first + k];
            if (e.state != RayCamera::kHit) continue;
            ++hits;
            for (int c = 0; c < 3; ++c) sum[c] += e.w.colour * e.rgb[c];
            flag_sum += e.w.colour * e.flag;
            colour_sum += e.w.colour;
            t_sum += e.w.depth * e.hit.t;
            w_sum += e.w.depth;
        }
        if (hits == 0) continue;
        counts.kept += hits;
        Shaded& s = out[i];
        s.hit = true;
        for (int c = 0; c < 3; ++c) s.rgb[c] = sum[c] / colour_sum;
        s.flag = flag_sum / colour_sum;
        s.depth = (t_sum / w_sum) * (planar ? ray.d.dot(ctx.view.axis()) : 1.0);
        s.weight = w_sum;
    }
}

SampleWeights RayRenderer::Impl::weightsOf(const ViewContext& ctx, const CameraHit& hit,
                                           const Vec3d& d, double pixel_angle,
                                           float confidence) const {
    const SurfelSet& surfels = ctx.scenes[hit.slot]->surfels();
    const double cos_view =
        std::max(kGrazingCosine, std::abs(double(surfels.normal(hit.surfel).dot(d.cast<float>()))));
    const double view_footprint = 0.5 * hit.t * pixel_angle / cos_view;
    return sampleWeights(double(hit.weight), view_footprint / surfels.radius(hit.surfel),
                         confidence);
}

float RayRenderer::Impl::sampleHit(const ViewContext& ctx, CameraHit& hit, const Vec3d& d,
                                   float* rgb, float* flag) const {
    const int c = ctx.candidates[hit.slot];
    const View& input = light_field.views[c];
    const Camera& cam = cameras[c];
    const SurfelSet& surfels = ctx.scenes[hit.slot]->surfels();
    // The ray in the input camera's frame: o + t·dir.
    const Vec3d& o = ctx.view_centres[hit.slot];
    const Vec3d dir = cam.R_wc.transpose() * d;
    // Colour where the disc was hit blends best across cameras (measured); depth moves on
    // to the depth map, one step along the ray (exact on planes and at the camera's own
    // pixel centres, within 1e-4 on curved surfaces).
    SurfaceSample sample;
    const auto px = cam.projectCamera(o + double(hit.t) * dir);
    if (!input.flag.empty()) {
        *flag =
            px ? bilinearClamped(input.flag, *px) : input.flag.pixels[surfels.pixel(hit.surfel)];
    }
    if (px &&
        sampleOnSurface(input, surfels, hit.surfel, *px, settings.surfels.edge_threshold, sample)) {
        std::copy(sample.rgb, sample.rgb + 3, rgb);
        // Beside a missing neighbour the depth would be extrapolated: the disc is better.
        const double refined =
            sample.complete ? alongRayAtDepth(cam, o, dir, sample.depth) : double(hit.t);
        // A refinement that leaves the surfel's neighbourhood is not trusted.
        if (std::abs(refined - hit.t) <= settings.surfels.edge_threshold * hit.t) {
            hit.t = float(refined);
        }
        return sample.confidence;
    }
    const std::uint32_t own_pixel = surfels.pixel(hit.surfel);
    const float* own = &input.color.pixels[3 * std::size_t(own_pixel)];
    std::copy(own, own + 3, rgb);
    return (surfels.pixel_flags[own_pixel] & kEdgePixel) ? 0.0f : 1.0f;
}

}  // namespace odibr
