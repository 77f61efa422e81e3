// The ray renderer's depth-edge band: the colour of pixels on the view's own depth edges from
// stratified own-hit rays, so that a pixel mixes both surfaces by coverage as a camera's pixel
// does, at pixel scale or over s × s sub-pixels.

#include <algorithm>

#include "ray/ray_renderer_impl.h"

namespace odibr {

using namespace ray;

namespace {

// The camera whose pixels are the s × s sub-pixels of the view's: the same rays through the
// same continuous positions, in pixel coordinates scaled by s.
Camera subdivided(const Camera& view, int s) {
    Camera fine = view;
    fine.width *= s, fine.height *= s;
    fine.fx *= s, fine.fy *= s, fine.cx *= s, fine.cy *= s;
    return fine;
}

// The pixels on or beside (3 × 3) a depth edge (touchesDepthEdge) of a film's depth, holes left
// out.
std::vector<std::uint8_t> edgeBand(const Image& depth, const std::vector<std::uint8_t>& holes,
                                   float threshold) {
    const int w = depth.width, h = depth.height;
    std::vector<std::uint8_t> edge(holes.size(), 0), band(holes.size(), 0);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const std::size_t p = std::size_t(y) * w + x;
            edge[p] = !holes[p] && touchesDepthEdge(depth, x, y, threshold);
        }
    }
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            if (holes[std::size_t(y) * w + x]) continue;
            bool near = false;
            for (int ny = std::max(0, y - 1); ny <= std::min(h - 1, y + 1) && !near; ++ny) {
                for (int nx = std::max(0, x - 1); nx <= std::min(w - 1, x + 1); ++nx) {
                    near = near || edge[std::size_t(ny) * w + nx];
                }
            }
            band[std::size_t(y) * w + x] = near;
        }
    }
    return band;
}

}  // namespace

void RayRenderer::Impl::stratifiedColours(const ViewContext& ctx, const TileCameras& tile,
                                          TraceCounts& counts, const std::vector<Pixel>& pixels,
                                          int n, std::vector<Vec3d>& rgb,
                                          std::vector<std::uint8_t>& has) const {
    thread_local std::vector<TileRay> rays;
    thread_local std::vector<Shaded> shaded;
    rays.clear();
    for (const Pixel& q : pixels) {
        // Each ray stands for its stratum: a footprint 1/n of the pixel's.
        const double angle = ctx.pixelAngleAt(q.x, q.y) / n;
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
                rays.push_back({{q.x + (i + 0.5) / n, q.y + (j + 0.5) / n}, angle});
            }
        }
    }
    shadeRays(ctx, tile, counts, rays, true, shaded);
    rgb.assign(pixels.size(), Vec3d::Zero());
    has.assign(pixels.size(), 0);
    for (std::size_t k = 0; k < pixels.size(); ++k) {
        double sum[3] = {0, 0, 0};
        int samples = 0;
        for (int r = 0; r < n * n; ++r) {
            const Shaded& s = shaded[k * std::size_t(n * n) + std::size_t(r)];
            if (!s.hit) continue;
            for (int c = 0; c < 3; ++c) sum[c] += s.rgb[c];
            ++samples;
        }
        if (samples == 0) continue;
        rgb[k] = Vec3d(sum[0] / samples, sum[1] / samples, sum[2] / samples);
        has[k] = 1;
    }
}

void RayRenderer::Impl::stratifiedEdgePass(const ViewContext& ctx, Film& film,
                                           const std::vector<std::uint8_t>* mask, int n) const {
    const Camera& view = ctx.view;
    const Image& centre_depth = film.depth;  // only colour is rewritten below
    const float threshold = settings.surfels.edge_threshold;
    forEachTile(ctx, mask,
                [&](int x0, int y0, int x1, int y1, const TileCameras& tile, TraceCounts& counts) {
                    thread_local std::vector<Pixel> pixels;
                    thread_local std::vector<Vec3d> rgb;
                    thread_local std::vector<std::uint8_t> has;
                    pixels.clear();
                    for (int y = y0; y < y1; ++y) {
                        for (int x = x0; x < x1; ++x) {
                            const std::size_t p = std::size_t(y) * view.width + x;
                            if ((mask && !(*mask)[p]) || film.holes[p] ||
                                !touchesDepthEdge(centre_depth, x, y, threshold)) {
                                continue;
                            }
                            pixels.push_back({x, y});
                        }
                    }
                    if (pixels.empty()) return;
                    stratifiedColours(ctx, tile, counts, pixels, n, rgb, has);
                    for (std::size_t k = 0; k < pixels.size(); ++k) {
                        if (!has[k]) continue;
                        const std::size_t p = std::size_t(pixels[k].y) * view.width + pixels[k].x;
                        for (int c = 0; c < 3; ++c) film.rgb.pixels[3 * p + c] = float(rgb[k][c]);
                    }
                });
}

void RayRenderer::Impl::subpixelEdgePass(const ViewContext& ctx, Film& film,
                                         const std::vector<std::uint8_t>* mask) const {
    const Camera& view = ctx.view;
    const int s = settings.edge_subdivision;
    std::vector<std::uint8_t> band =
        edgeBand(film.depth, film.holes, settings.surfels.edge_threshold);
    if (mask) {
        for (std::size_t p = 0; p < band.size(); ++p) band[p] = band[p] && (*mask)[p];
    }
    if (std::find(band.begin(), band.end(), 1) == band.end()) return;
    const Camera fine = subdivided(view, s);
    ViewContext fine_ctx = begin(fine);
    fine_ctx.traced_cameras = kTracedCamerasInEdgeBand;
    fine_ctx.sample = ctx.sample;
    const int ts = settings.tile_size;
    const int tiles_x = (view.width + ts - 1) / ts, tiles_y = (view.height + ts - 1) / ts;
    tbb::parallel_for(0, tiles_x * tiles_y, [&](int tile_index) {
        throwIfInterrupted();
        const int x0 = (tile_index % tiles_x) * ts, y0 = (tile_index / tiles_x) * ts;
        subpixelTile(fine_ctx, s, x0, y0, std::min(x0 + ts, view.width),
                     std::min(y0 + ts, view.height), band, film);
    });
}

void RayRenderer::Impl::subpixelTile(const ViewContext& fine_ctx, int s, int x0, int y0, int x1,
                                     int y1, const std::vector<std::uint8_t>& band,
                                     Film& film) const {
    const int width = film.width(), height = film.height();
    const auto in_band = [&](int x, int y) { return band[std::size_t(y) * width + x] != 0; };
    bool any = false;
    for (int y = y0; y < y1 && !any; ++y) {
        for (int x = x0; x < x1 && !any; ++x) any = in_band(x, y);
    }
    if (!any) return;
    // The tile's sub-pixels and those of a one-pixel rim, whose depths decide the edges of the
    // tile's own (as the whole view's would).
    const int rx0 = std::max(0, x0 - 1), ry0 = std::max(0, y0 - 1);
    const int rx1 = std::min(width, x1 + 1), ry1 = std::min(height, y1 + 1);
    const int fx0 = rx0 * s, fy0 = ry0 * s, fw = (rx1 - rx0) * s, fh = (ry1 - ry0) * s;
    thread_local TileCameras cams;
    selectTileCameras(fine_ctx, fx0, fy0, fx0 + fw, fy0 + fh, cams);
    TraceCounts counts;
    // Centre rays of the band's sub-pixels; outside the band a sub-pixel takes its pixel's
    // depth, so that the band's rim is no edge.
    thread_local std::vector<TileRay> rays;
    thread_local std::vector<std::size_t> traced;
    thread_local std::vector<Shaded> shaded;
    rays.clear();
    traced.clear();
    Image depth(fw, fh, 1);
    std::vector<std::uint8_t> hit(std::size_t(fw) * fh, 0);
    std::vector<Vec3d> colour(std::size_t(fw) * fh, Vec3d::Zero());
    std::vector<double> flag(has_flags ? std::size_t(fw) * fh : 0, 0.0);
    for (int j = 0; j < fh; ++j) {
        for (int i = 0; i < fw; ++i) {
            const int x = rx0 + i / s, y = ry0 + j / s;
            const std::size_t q = std::size_t(j) * fw + i;
            if (in_band(x, y)) {
                rays.push_back(
                    {{fx0 + i + 0.5, fy0 + j + 0.5}, fine_ctx.pixelAngleAt(fx0 + i, fy0 + j)});
                traced.push_back(q);
            } else {
                depth.pixels[q] = film.depth.at(x, y);
            }
        }
    }
    shadeRays(fine_ctx, cams, counts, rays, false, shaded);
    for (std::size_t k = 0; k < rays.size(); ++k) {
        const Shaded& sh = shaded[k];
        if (!sh.hit) continue;
        const std::size_t q = traced[k];
        hit[q] = 1;
        depth.pixels[q] = float(sh.depth);
        colour[q] = Vec3d(float(sh.rgb[0]), float(sh.rgb[1]), float(sh.rgb[2]));
        if (has_flags) flag[q] = float(sh.flag);
    }
    // A view pixel keeps at least n × n stratified rays: ⌈n / s⌉ per axis in each sub-pixel of
    // the tile on an edge of the sub-pixels' depth.
    const int n = (settings.edge_samples_per_axis + s - 1) / s;
    const float threshold = settings.surfels.edge_threshold;
    thread_local std::vector<Pixel> edge;
    thread_local std::vector<std::size_t> edge_index;
    thread_local std::vector<Vec3d> stratified;
    thread_local std::vector<std::uint8_t> has;
    edge.clear();
    edge_index.clear();
    for (int j = (y0 - ry0) * s; j < (y1 - ry0) * s; ++j) {
        for (int i = (x0 - rx0) * s; i < (x1 - rx0) * s; ++i) {
            const std::size_t q = std::size_t(j) * fw + i;
            if (!hit[q] || !touchesDepthEdge(depth, i, j, threshold)) continue;
            edge.push_back({fx0 + i, fy0 + j});
            edge_index.push_back(q);
        }
    }
    if (!edge.empty()) {
        stratifiedColours(fine_ctx, cams, counts, edge, n, stratified, has);
        for (std::size_t k = 0; k < edge.size(); ++k) {
            if (has[k]) colour[edge_index[k]] = stratified[k];
        }
    }
    // Each band pixel: the mean of its sub-pixels that hit something, in linear light.
    for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
            if (!in_band(x, y)) continue;
            double rgb[3] = {0, 0, 0}, flag_sum = 0;
            int hits = 0;
            for (int j = (y - ry0) * s; j < (y - ry0 + 1) * s; ++j) {
                for (int i = (x - rx0) * s; i < (x - rx0 + 1) * s; ++i) {
                    const std::size_t q = std::size_t(j) * fw + i;
                    if (!hit[q]) continue;
                    for (int c = 0; c < 3; ++c) rgb[c] += colour[q][c];
                    if (has_flags) flag_sum += flag[q];
                    ++hits;
                }
            }
            if (hits == 0) continue;
            const std::size_t p = std::size_t(y) * width + x;
            for (int c = 0; c < 3; ++c) film.rgb.pixels[3 * p + c] = float(rgb[c] / hits);
            if (has_flags) film.flag.pixels[p] = float(flag_sum / hits);
        }
    }
    addCounts(counts);
}

}  // namespace odibr
