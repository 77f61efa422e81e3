// The ray renderer's view and tile stage: a view's candidate cameras and their scenes, each
// tile's cameras, and the passes over a view (centre rays, then the depth-edge band).

#include "ray/ray_renderer.h"

#include <unistd.h>

#include <algorithm>
#include <numeric>
#include <utility>

#include "odibr/error.h"
#include "ray/ray_renderer_impl.h"

namespace odibr {

using namespace ray;

std::size_t defaultMemoryBudget() {
    const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
    const std::size_t physical =
        pages > 0 && page > 0 ? std::size_t(pages) * std::size_t(page) : std::size_t(8) << 30;
    return physical / 2;
}

std::size_t estimatedSceneBytes(const LightField& light_field) {
    std::size_t total = 0;
    for (const View& view : light_field.views) total += estimatedSceneBytes(view);
    return total;
}

RaySettings raySettingsOf(const RenderOptions& options, double radius) {
    RaySettings settings;
    settings.blend = options.blend;
    settings.blend.window.radius = radius;
    settings.surfels = options.surfels;
    settings.max_memory_bytes = options.max_memory_bytes;
    settings.tile_size = options.tile_size;
    settings.edge_samples_per_axis = options.edge_samples_per_axis;
    settings.edge_subdivision = options.edge_subdivision;
    settings.exact = options.exact;
    return settings;
}

double ray::pixelAngle(const Camera& view, int x, int y) {
    return std::hypot(
        (view.rayDirection({x + 1.0, y + 0.5}) - view.rayDirection({x + 0.0, y + 0.5})).norm(),
        (view.rayDirection({x + 0.5, y + 1.0}) - view.rayDirection({x + 0.5, y + 0.0})).norm());
}

RayRenderer::Impl::Impl(std::shared_ptr<const LightField> lf, const RaySettings& s)
    : owner(std::move(lf)),
      light_field(*owner),
      settings(s),
      cameras(light_field.cameras()),
      origin(rigCentre(cameras)),
      cache(light_field, origin, s.surfels,
            s.max_memory_bytes ? s.max_memory_bytes : defaultMemoryBudget()) {
    for (const Camera& c : cameras) {
        centres.push_back((c.C - origin).cast<float>());
        axes.push_back(c.windowAxis().cast<float>());
    }
    std::vector<int> by_name(cameras.size());
    std::iota(by_name.begin(), by_name.end(), 0);
    std::stable_sort(by_name.begin(), by_name.end(),
                     [&](int a, int b) { return cameras[a].name < cameras[b].name; });
    name_rank.resize(cameras.size());
    for (std::size_t r = 0; r < by_name.size(); ++r) name_rank[by_name[r]] = int(r);
    for (const View& v : light_field.views) has_flags = has_flags || !v.flag.empty();
}

ViewContext RayRenderer::Impl::begin(const Camera& view) const {
    ViewContext ctx(view,
                    camerasWithinWindow(viewCone(view), cameras, settings.blend.window.radius),
                    (view.C - origin).cast<float>());
    ctx.scenes = cache.acquire(ctx.candidates);
    for (int c : ctx.candidates) {
        ctx.view_centres.push_back(cameras[c].toCamera(view.C));
        ctx.windows.emplace_back(ctx.origin_f, centres[c], axes[c]);
    }
    if (view.projection == Projection::Equirectangular) {
        for (int y = 0; y < view.height; ++y)
            ctx.row_pixel_angles.push_back(pixelAngle(view, 0, y));
    }
    return ctx;
}

void RayRenderer::Impl::selectTileCameras(const ViewContext& ctx, int x0, int y0, int x1, int y1,
                                          TileCameras& tile) const {
    tile.slots.clear();
    tile.ranks.clear();
    tile.windows.clear();
    for (int c : camerasWithinWindow(pixelRegionCone(ctx.view, x0, y0, x1, y1), cameras,
                                     settings.blend.window.radius, &ctx.candidates)) {
        const int slot = int(std::find(ctx.candidates.begin(), ctx.candidates.end(), c) -
                             ctx.candidates.begin());
        tile.slots.push_back(slot);
        tile.ranks.push_back(name_rank[c]);
        tile.windows.add(ctx.windows[slot]);
    }
}

void RayRenderer::Impl::addCounts(const TraceCounts& counts) const {
    rays.fetch_add(counts.rays, std::memory_order_relaxed);
    camera_rays.fetch_add(counts.camera_rays, std::memory_order_relaxed);
    queries.fetch_add(counts.queries, std::memory_order_relaxed);
    gathered.fetch_add(counts.gathered, std::memory_order_relaxed);
    kept.fetch_add(counts.kept, std::memory_order_relaxed);
}

Film RayRenderer::Impl::centrePass(const ViewContext& ctx,
                                   const std::vector<std::uint8_t>* mask) const {
    const Camera& view = ctx.view;
    Film film(view.width, view.height);
    if (has_flags) film.flag = Image(view.width, view.height, 1);
    if (mask) {
        for (std::size_t p = 0; p < film.holes.size(); ++p) film.holes[p] = !(*mask)[p];
    }
    forEachTile(ctx, mask,
                [&](int x0, int y0, int x1, int y1, const TileCameras& tile, TraceCounts& counts) {
                    thread_local std::vector<TileRay> rays;
                    thread_local std::vector<std::size_t> pixels;
                    thread_local std::vector<Shaded> shaded;
                    rays.clear();
                    pixels.clear();
                    for (int y = y0; y < y1; ++y) {
                        for (int x = x0; x < x1; ++x) {
                            const std::size_t p = std::size_t(y) * view.width + x;
                            if (mask && !(*mask)[p]) continue;
                            rays.push_back({{x + 0.5, y + 0.5}, ctx.pixelAngleAt(x, y)});
                            pixels.push_back(p);
                        }
                    }
                    shadeRays(ctx, tile, counts, rays, false, shaded);
                    for (std::size_t i = 0; i < rays.size(); ++i) {
                        const std::size_t p = pixels[i];
                        const Shaded& s = shaded[i];
                        if (!s.hit) {
                            film.holes[p] = 1;
                            continue;
                        }
                        for (int k = 0; k < 3; ++k) film.rgb.pixels[3 * p + k] = float(s.rgb[k]);
                        if (has_flags) film.flag.pixels[p] = float(s.flag);
                        film.depth.pixels[p] = float(s.depth);
                        film.weight.pixels[p] = float(s.weight);
                    }
                });
    return film;
}

Film RayRenderer::Impl::render(const Camera& view, const std::vector<std::uint8_t>* mask,
                               bool sample) const {
    ViewContext ctx = begin(view);
    ctx.sample = sample;
    // The ray through each pixel centre gives colour, flag, depth and weight.
    Film film = centrePass(ctx, mask);
    // Where the view's own depth has an edge, colour is the mean of n × n stratified rays, so
    // that the pixel mixes both surfaces by coverage as a camera's pixel does. Each camera
    // contributes its own first hit there: the blend then follows the cameras' average
    // silhouette, where the z-band would follow their union and grow the near surface. Depth
    // stays that of the centre ray, never a mix of two surfaces.
    if (settings.edge_subdivision > 1) {
        subpixelEdgePass(ctx, film, mask);
    } else if (settings.edge_samples_per_axis > 1) {
        stratifiedEdgePass(ctx, film, mask, settings.edge_samples_per_axis);
    }
    return film;
}

RayRenderer::RayRenderer(std::shared_ptr<const LightField> light_field, RaySettings settings)
    : m_impl(std::make_unique<Impl>(std::move(light_field), settings)) {}

RayRenderer::~RayRenderer() = default;

Film RayRenderer::render(const Camera& view) const {
    return m_impl->render(view, nullptr);
}

Film RayRenderer::renderPixels(const Camera& view, const std::vector<std::uint8_t>& mask) const {
    if (mask.size() != std::size_t(view.width) * view.height) {
        throw Error("", "mask", std::to_string(mask.size()),
                    "expected one entry per pixel of view '" + view.name + "'");
    }
    return m_impl->render(view, &mask);
}

std::size_t RayRenderer::traceOnly(const Camera& view) const {
    const std::size_t before = m_impl->kept.load();
    (void)m_impl->render(view, nullptr, false);
    return m_impl->kept.load() - before;
}

std::size_t RayRenderer::sceneBytesFor(const Camera& view) const {
    return m_impl->cache.bytesNeeded(
        camerasWithinWindow(viewCone(view), m_impl->cameras, m_impl->settings.blend.window.radius));
}

void RayRenderer::prepare(const std::vector<Camera>& views) const {
    std::vector<int> all;
    for (const Camera& view : views) {
        const std::vector<int> needed = camerasWithinWindow(viewCone(view), m_impl->cameras,
                                                            m_impl->settings.blend.window.radius);
        // Refused here, before anything is built or written, not part-way through the views.
        m_impl->cache.requireFits(needed, "view '" + view.name + "'");
        for (int c : needed) {
            if (std::find(all.begin(), all.end(), c) == all.end()) all.push_back(c);
        }
    }
    std::sort(all.begin(), all.end());
    // Beyond the budget, scenes are built view by view as render() needs them.
    if (m_impl->cache.fits(all)) (void)m_impl->cache.acquire(all);
}

const BlendSettings& RayRenderer::blend() const {
    return m_impl->settings.blend;
}

RenderStats RayRenderer::stats() const {
    const SceneCache::Stats cache = m_impl->cache.stats();
    RenderStats s;
    s.rays = m_impl->rays.load();
    s.camera_rays = m_impl->camera_rays.load();
    s.bvh_queries = m_impl->queries.load();
    s.gathered = m_impl->gathered.load();
    s.scene_builds = cache.builds;
    s.surfels = cache.surfels;
    s.scene_bytes_peak = cache.bytes_peak;
    s.build_seconds = cache.build_seconds;
    return s;
}

}  // namespace odibr
