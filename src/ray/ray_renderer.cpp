#include "ray/ray_renderer.h"

#include <tbb/parallel_for.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>
#include <utility>

#include "embree_scene.h"
#include "odibr/error.h"
#include "odibr/interrupt.h"
#include "scene_cache.h"

namespace odibr {

std::size_t defaultMemoryBudget() {
    const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
    const std::size_t physical =
        pages > 0 && page > 0 ? std::size_t(pages) * std::size_t(page) : std::size_t(8) << 30;
    return physical / 2;
}

namespace {

// The angular size of a pixel (its diagonal), for the footprint of a view pixel on a surface.
double pixelAngle(const Camera& view, int x, int y) {
    return std::hypot(
        (view.rayDirection({x + 1.0, y + 0.5}) - view.rayDirection({x + 0.0, y + 0.5})).norm(),
        (view.rayDirection({x + 0.5, y + 1.0}) - view.rayDirection({x + 0.5, y + 0.0})).norm());
}

// Active cameras below this fraction of a ray's strongest weight are not traced (no loss on
// the classroom rig, 18 % fewer queries).
constexpr float kMinRelativeWeight = 0.1f;

struct ActiveCamera {
    float weight;
    int slot;  // index into the view's scene list
    int rank;  // the camera's place in name order, which breaks ties between equal weights
};

// Counted by one tile, added to the renderer's totals once the tile is done.
struct TraceCounts {
    std::size_t rays = 0;
    std::size_t camera_rays = 0;  // active cameras
    std::size_t queries = 0;      // first-hit queries in a camera's scene
    std::size_t gathered = 0;     // hits taken from a camera's depth map instead
};

// The strongest cameras of a ray that are always traced before the other active cameras are
// gathered at the surface they found. One: the strongest camera sits nearest the ray, and sees
// what the view sees but for silhouettes.
constexpr std::size_t kTracedCameras = 1;
// In the depth-edge band, where the cameras' silhouettes differ, a second camera confirms the
// strongest one's hit before the others are gathered there (classroom: psnr_edge 34.98 → 35.00).
constexpr std::size_t kTracedCamerasInEdgeBand = 2;

// On own-hit rays the cameras are traced in weight order until those left to gather hold at most
// this share of the ray's window weight (classroom: psnr_edge 35.00 against 35.03 tracing all;
// at 0.3 it is 34.98).
constexpr float kOwnHitGatheredShare = 0.15f;

// How far past its image, in pixels, a camera's border discs may reach.
constexpr double kBorderReach = 2.0;

struct CameraHit {
    float t;
    float weight;
    int slot;
    unsigned surfel;
};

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
    // Which of the 4 × 4 pixels around (x0, y0) lie on the surfel's plane.
    bool on[4][4];
    int x_of[4];
    bool all_on = true;
    for (int i = 0; i < 4; ++i) {
        int x = x0 - 1 + i;
        if (cam.hasFullLongitude()) x = (x + cam.width) % cam.width;
        x_of[i] = x;
    }
    for (int j = 0; j < 4; ++j) {
        const int y = y0 - 1 + j;
        for (int i = 0; i < 4; ++i) {
            const int x = x_of[i];
            bool agrees = false;
            if (x >= 0 && y >= 0 && x < cam.width && y < cam.height) {
                // Either a small jump from the surfel's own depth or, on a slanted surface, the
                // depth its plane predicts along this pixel's ray says whether the pixel is on
                // the surfel's surface (the first is cheaper and robust to noisy normals).
                const float z = view.depth.at(x, y);
                agrees = z > 0 && sameSurface(z, own_depth, edge_threshold);
                if (z > 0 && !agrees) {
                    const double predicted = depthOnPlane(cam, x, y, plane_normal, plane);
                    agrees = predicted > 0 && sameSurface(z, float(predicted), edge_threshold);
                }
            }
            on[j][i] = agrees;
            all_on = all_on && agrees;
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

// The sub-pixels of a fine camera whose pixel of the view is marked.
std::vector<std::uint8_t> subpixelMask(const std::vector<std::uint8_t>& marked, int width,
                                       const Camera& fine) {
    const int s = fine.width / width;
    std::vector<std::uint8_t> mask(std::size_t(fine.width) * fine.height);
    for (int y = 0; y < fine.height; ++y) {
        for (int x = 0; x < fine.width; ++x) {
            mask[std::size_t(y) * fine.width + x] = marked[std::size_t(y / s) * width + x / s];
        }
    }
    return mask;
}

// Outside the band a sub-pixel takes its pixel's depth, so that the band's rim is no edge.
void fillOutsideMask(Image& fine_depth, const std::vector<std::uint8_t>& mask, const Image& depth,
                     int s) {
    for (int y = 0; y < fine_depth.height; ++y) {
        for (int x = 0; x < fine_depth.width; ++x) {
            if (!mask[std::size_t(y) * fine_depth.width + x]) {
                fine_depth.at(x, y) = depth.at(x / s, y / s);
            }
        }
    }
}

}  // namespace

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

struct RayRenderer::Impl {
    std::shared_ptr<const LightField> owner;
    const LightField& light_field;
    RaySettings settings;
    std::vector<Camera> cameras;
    Vec3d origin;
    std::vector<Vec3f> centres, axes;  // rebased to origin, for the per-ray window test
    // Each camera's place in name order: ties between equal weights are broken by it, so that
    // the blend's summation order does not depend on the order of the inputs.
    std::vector<int> name_rank;
    mutable SceneCache cache;
    mutable std::atomic<std::size_t> rays{0}, camera_rays{0}, queries{0}, gathered{0};
    bool has_flags = false;  // some input carries View::flag

    Impl(std::shared_ptr<const LightField> lf, const RaySettings& s)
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

    // The film of a view, of only the pixels `mask` marks when it is given.
    Film render(const Camera& view, const std::vector<std::uint8_t>* mask) const;

    // Everything one view's tiles share.
    struct ViewContext {
        ViewContext(const Camera& v, std::vector<int> c, const Vec3f& o)
            : view(v), candidates(std::move(c)), origin_f(o) {}

        const Camera& view;
        std::vector<int> candidates;                             // cameras the view can activate
        std::vector<std::shared_ptr<const SurfelScene>> scenes;  // aligned with candidates
        Vec3f origin_f;                                          // the view centre, rebased
        std::vector<Vec3d> view_centres;        // the view centre in each candidate's camera frame
        std::vector<WindowFromCentre> windows;  // each candidate's window from the view centre
        std::size_t traced_cameras = kTracedCameras;  // traced before the others are gathered
        // Per row, where a pixel's angle depends on its row only (equirectangular views).
        std::vector<double> row_pixel_angles;

        [[nodiscard]] double pixelAngleAt(int x, int y) const {
            return row_pixel_angles.empty() ? pixelAngle(view, x, y) : row_pixel_angles[y];
        }
    };

    // The cameras some ray of a tile may activate: indices into the view's scene list, and
    // their windows (aligned).
    struct TileCameras {
        std::vector<int> slots;
        std::vector<int> ranks;  // name_rank
        WindowsFromCentre windows;
    };

    ViewContext begin(const Camera& view) const {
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

    // Calls per_pixel(x, y, tile, counts) for every pixel (that `mask` marks, when given), in
    // parallel over tiles, with the tile's candidate cameras and counts. Tiles without a marked
    // pixel are skipped whole.
    template <typename PerPixel>
    void forEachPixel(const ViewContext& ctx, const std::vector<std::uint8_t>* mask,
                      PerPixel&& per_pixel) const {
        const Camera& view = ctx.view;
        const int ts = settings.tile_size;
        const int tiles_x = (view.width + ts - 1) / ts, tiles_y = (view.height + ts - 1) / ts;
        const auto marked = [&](int x, int y) {
            return !mask || (*mask)[std::size_t(y) * view.width + x];
        };
        tbb::parallel_for(0, tiles_x * tiles_y, [&](int tile_index) {
            throwIfInterrupted();  // an exception cancels the remaining tiles
            const int x0 = (tile_index % tiles_x) * ts, y0 = (tile_index / tiles_x) * ts;
            const int x1 = std::min(x0 + ts, view.width), y1 = std::min(y0 + ts, view.height);
            bool any = !mask;
            for (int y = y0; y < y1 && !any; ++y) {
                for (int x = x0; x < x1 && !any; ++x) any = marked(x, y);
            }
            if (!any) return;
            thread_local TileCameras tile;
            selectTileCameras(ctx, x0, y0, x1, y1, tile);
            TraceCounts counts;
            for (int y = y0; y < y1; ++y) {
                for (int x = x0; x < x1; ++x) {
                    if (marked(x, y)) per_pixel(x, y, tile, counts);
                }
            }
            addCounts(counts);
        });
    }

    // The cameras whose windows some ray of the pixel rectangle [x0, x1) × [y0, y1) may cross.
    void selectTileCameras(const ViewContext& ctx, int x0, int y0, int x1, int y1,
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

    void addCounts(const TraceCounts& counts) const {
        rays.fetch_add(counts.rays, std::memory_order_relaxed);
        camera_rays.fetch_add(counts.camera_rays, std::memory_order_relaxed);
        queries.fetch_add(counts.queries, std::memory_order_relaxed);
        gathered.fetch_add(counts.gathered, std::memory_order_relaxed);
    }

    // Traces the ray through a continuous pixel position: its active cameras (by the disk
    // window, heaviest first) and their first hits within the z-band of the nearest. Later
    // cameras only search up to that band, which Embree uses to cull. With `own_hits` an active
    // camera also keeps a farther first hit when its own image sees past the nearest hit.
    // Unless the settings ask for exact traces, only the strongest cameras are traced and the
    // others' hits are gathered at the surface they found (gatherHit), each traced after all
    // where its depth map cannot tell.
    void traceRay(const ViewContext& ctx, const TileCameras& tile, const Vec2d& px, Vec3d& d,
                  std::vector<CameraHit>& hits, TraceCounts& counts, bool own_hits = false) const {
        thread_local std::vector<ActiveCamera> active;
        thread_local std::vector<float> squared_distances;
        d = ctx.view.rayDirection(px);
        const Vec3f df = d.cast<float>();
        squared_distances.resize(tile.slots.size());
        tile.windows.squaredDistances(df, squared_distances.data());
        active.clear();
        float strongest = 0;
        for (std::size_t i = 0; i < tile.slots.size(); ++i) {
            const float w = settings.blend.window.weightOfSquared(squared_distances[i]);
            if (w > 0) active.push_back({w, tile.slots[i], tile.ranks[i]});
            strongest = std::max(strongest, w);
        }
        // Cameras far weaker than the ray's strongest change its colour little but cost a
        // full trace each.
        const float floor = strongest * kMinRelativeWeight;
        active.erase(std::remove_if(active.begin(), active.end(),
                                    [&](const ActiveCamera& a) { return a.weight < floor; }),
                     active.end());
        std::sort(active.begin(), active.end(), [](const ActiveCamera& a, const ActiveCamera& b) {
            return a.weight != b.weight ? a.weight > b.weight : a.rank < b.rank;
        });
        ++counts.rays;
        counts.camera_rays += active.size();

        hits.clear();
        const float band = 1.0f + settings.blend.zband;
        float t_limit = std::numeric_limits<float>::infinity();
        float t_min = t_limit;
        const auto trace = [&](const ActiveCamera& a) {
            SurfelScene::Hit hit;
            if (own_hits) t_limit = std::numeric_limits<float>::infinity();
            ++counts.queries;
            if (!ctx.scenes[a.slot]->intersect(ctx.origin_f, df, t_limit, hit)) return;
            hits.push_back({hit.t, a.weight, a.slot, hit.surfel});
            if (hit.t < t_min) {
                t_min = hit.t;
                t_limit = std::nextafter(t_min * band, std::numeric_limits<float>::infinity());
            }
        };
        // Traced: the strongest cameras, any after them until one hits and, on own-hit rays (where
        // cameras disagree about silhouettes, which a depth map cannot tell), all but a small
        // share of the window weight. The others are gathered at the nearest surface found.
        float untraced = 0;  // own-hit rays: the window weight not traced yet
        if (own_hits) {
            for (const ActiveCamera& a : active) untraced += a.weight;
        }
        const float gathered_share = kOwnHitGatheredShare * untraced;
        // A first hit beside a depth edge of its camera may have missed a thin or near surface
        // that the next camera sees: then that one is traced too.
        const auto besideEdge = [&](const CameraHit& h) {
            const SurfelSet& surfels = ctx.scenes[h.slot]->surfels();
            return (surfels.pixel_flags[surfels.pixel(h.surfel)] & kEdgePixel) != 0;
        };
        std::size_t next = 0;
        while (next < active.size() && (settings.exact || next < ctx.traced_cameras ||
                                        hits.empty() || (own_hits && untraced > gathered_share) ||
                                        (next <= kTracedCameras && besideEdge(hits.front())))) {
            untraced -= active[next].weight;
            trace(active[next++]);
        }
        const float t_found = t_min;
        for (; next < active.size(); ++next) {
            CameraHit hit;
            switch (gatherHit(ctx, active[next], d, df, t_found, own_hits, hit)) {
                case Gathered::Hit:
                    hits.push_back(hit);
                    t_min = std::min(t_min, hit.t);
                    [[fallthrough]];
                case Gathered::Miss:
                    ++counts.gathered;
                    break;
                case Gathered::Unknown:
                    trace(active[next]);
                    break;
            }
        }
        const Vec3d nearest = ctx.view.C + double(t_min) * d;
        hits.erase(std::remove_if(hits.begin(), hits.end(),
                                  [&](const CameraHit& h) {
                                      if (withinZBand(h.t, t_min, settings.blend.zband))
                                          return false;
                                      return !own_hits ||
                                             !seesPast(ctx.candidates[h.slot], nearest);
                                  }),
                   hits.end());
    }

    // An active camera's first hit on the view ray d (df in float), taken from its depth map
    // instead of its scene, given the nearest surface point the traced cameras found at t. The
    // point projects into the camera onto a pixel that
    //   - sees that same surface and touches no depth edge: the ray meets that pixel's disc
    //     (discs cover their pixel's footprint) and nothing of this camera in front of it;
    //   - lies outside the image, has no depth, or sees a nearer surface (the point is hidden
    //     from the camera): the camera has no surface there, and a surface of its own in front
    //     of the point would have been one of the traced cameras' too;
    //   - sees a farther surface: no hit near the point either, but with `own_hits` the camera's
    //     own farther hit counts, which only a trace finds;
    //   - touches a depth edge: the camera's discs there are cut to the edge, so only a trace
    //     tells whether the ray meets one.
    enum class Gathered { Hit, Miss, Unknown };
    Gathered gatherHit(const ViewContext& ctx, const ActiveCamera& a, const Vec3d& d,
                       const Vec3f& df, float t, bool own_hits, CameraHit& out) const {
        const int c = ctx.candidates[a.slot];
        const Camera& cam = cameras[c];
        const Vec3d p = ctx.view_centres[a.slot] + double(t) * (cam.R_wc.transpose() * d);
        const auto px = cam.projectCamera(p);
        if (!px) return Gathered::Miss;
        if (!cam.contains(*px)) {
            // Discs of the border pixels reach a little past the image.
            const bool near = px->x() > -kBorderReach && px->y() > -kBorderReach &&
                              px->x() < cam.width + kBorderReach &&
                              px->y() < cam.height + kBorderReach;
            return near ? Gathered::Unknown : Gathered::Miss;
        }
        const int x = int(px->x()), y = int(px->y());
        const std::size_t pixel = std::size_t(y) * cam.width + std::size_t(x);
        const SurfelSet& surfels = ctx.scenes[a.slot]->surfels();
        if (surfels.surfel_of_pixel[pixel] == kNoSurfel) return Gathered::Miss;
        const std::uint8_t flags = surfels.pixel_flags[pixel];
        if (flags & kEdgePixel) return Gathered::Unknown;
        // The disc a trace would meet first: the nearest of those within reach that the ray
        // crosses (neighbouring discs overlap, and on a slanted or curved surface one of them may
        // lie in front of the pixel's own).
        // Pixels whose centre lies within the disc radius of the point, along both axes.
        const double reach = discReachPixels(flags);
        const int x0 = std::max(0, int(std::ceil(px->x() - 0.5 - reach)));
        const int x1 = std::min(cam.width - 1, int(std::floor(px->x() - 0.5 + reach)));
        const int y0 = std::max(0, int(std::ceil(px->y() - 0.5 - reach)));
        const int y1 = std::min(cam.height - 1, int(std::floor(px->y() - 0.5 + reach)));
        float t_first = std::numeric_limits<float>::infinity();
        std::uint32_t first = kNoSurfel;
        for (int ny = y0; ny <= y1; ++ny) {
            const std::uint32_t* row = &surfels.surfel_of_pixel[std::size_t(ny) * cam.width];
            for (int nx = x0; nx <= x1; ++nx) {
                const std::uint32_t s = row[nx];
                if (s == kNoSurfel) continue;
                const Vec3f n = surfels.normal(s);
                const float facing = n.dot(df);
                const Vec3f centre = surfels.centre(s) - ctx.origin_f;
                const float t_disc = centre.dot(n) / facing;
                if (!(t_disc > 0 && t_disc < t_first)) continue;
                const float r = surfels.radius(s);
                if ((df * t_disc - centre).squaredNorm() > r * r) continue;
                t_first = t_disc, first = s;
            }
        }
        if (first == kNoSurfel) return Gathered::Unknown;
        // The same surface: the pixel's depth agrees or, across a slanted pixel whose depth
        // varies more than that, the disc meets the ray at the point.
        const float seen = light_field.views[c].depth.pixels[pixel];
        const float depth = float(cam.depthOf(p));
        const float zband = settings.blend.zband;
        if (!sameSurface(seen, depth, zband) && !sameSurface(t_first, t, zband)) {
            return own_hits ? Gathered::Unknown : Gathered::Miss;
        }
        out = {t_first, a.weight, a.slot, first};
        return Gathered::Hit;
    }

    // Whether camera c's own depth map shows something behind a point (so that its farther
    // hit is a real disagreement about a silhouette, not a point the camera never saw).
    bool seesPast(int c, const Vec3d& point) const {
        const Camera& cam = cameras[c];
        const Vec3d p = cam.toCamera(point);
        const auto px = cam.projectCamera(p);
        if (!px || !cam.contains(*px)) return false;
        const float z = light_field.views[c].depth.at(int(px->x()), int(px->y()));
        return z > 0 && !withinZBand(z, float(cam.depthOf(p)), settings.blend.zband);
    }

    // The blend of the ray through a continuous pixel position; false for a miss.
    struct Shaded {
        double rgb[3], flag, depth, weight;
    };
    bool shade(const ViewContext& ctx, const TileCameras& tile, TraceCounts& counts,
               const Vec2d& px, double pixel_angle, bool own_hits, Shaded& out) const;
    // The pixel-centre rays of a view (of the pixels `mask` marks when it is given).
    Film centrePass(const ViewContext& ctx, const std::vector<std::uint8_t>* mask) const;
    // The shading of the pixel centre (x, y) of a view into pixel p of a film; false for a hole.
    bool shadeCentre(const ViewContext& ctx, const TileCameras& tile, TraceCounts& counts, int x,
                     int y, Film& film, std::size_t p) const;
    // The colour of the film's pixels on its own depth edges from n × n stratified rays.
    void stratifiedEdgePass(const ViewContext& ctx, Film& film,
                            const std::vector<std::uint8_t>* mask, int n) const;
    // The mean colour of n × n stratified own-hit rays through view pixel (x, y); false when
    // none hits.
    bool stratifiedColour(const ViewContext& ctx, const TileCameras& tile, TraceCounts& counts,
                          int x, int y, int n, double* rgb) const;
    // The colour of the film's edge band from s × s sub-pixels: edges are decided on the
    // sub-pixels' depth and each sub-pixel's colour weights its own, smaller footprint. The
    // sub-pixels are held one tile of the view at a time.
    void subpixelEdgePass(const Camera& view, Film& film,
                          const std::vector<std::uint8_t>* mask) const;
    // subpixelEdgePass on the band pixels of one tile [x0, x1) × [y0, y1).
    void subpixelTile(const ViewContext& fine_ctx, int s, int x0, int y0, int x1, int y1,
                      const std::vector<std::uint8_t>& band, Film& film) const;

    // The blending weights of a hit (blend.h), the detail from the view pixel's footprint on
    // the surfel against the camera pixel's (the surfel radius).
    SampleWeights weightsOf(const ViewContext& ctx, const CameraHit& hit, const Vec3d& d,
                            double pixel_angle, float confidence) const {
        const SurfelSet& surfels = ctx.scenes[hit.slot]->surfels();
        const double cos_view = std::max(
            kGrazingCosine, std::abs(double(surfels.normal(hit.surfel).dot(d.cast<float>()))));
        const double view_footprint = 0.5 * hit.t * pixel_angle / cos_view;
        return sampleWeights(double(hit.weight), view_footprint / surfels.radius(hit.surfel),
                             confidence);
    }

    // Colour of camera `slot` at a hit, and the hit moved onto that camera's depth map: the
    // surfel tells which surface the ray meets, the depth map where (exactly on planes, where
    // a neighbour's disc or a tangent disc on a curved surface would be off). The hit's t is
    // updated;
    // the returned colour confidence is in [0, 1] (see sampleOnSurface).
    float sampleHit(const ViewContext& ctx, CameraHit& hit, const Vec3d& d, float* rgb,
                    float* flag) const {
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
            *flag = px ? bilinearClamped(input.flag, *px)
                       : input.flag.pixels[surfels.pixel(hit.surfel)];
        }
        if (px && sampleOnSurface(input, surfels, hit.surfel, *px, settings.surfels.edge_threshold,
                                  sample)) {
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

    // The t at which o + t·dir (camera frame) has the given depth-map value.
    static double alongRayAtDepth(const Camera& cam, const Vec3d& o, const Vec3d& dir,
                                  double depth) {
        if (cam.projection == Projection::Perspective) {
            return std::abs(dir.z()) < 1e-12 ? std::numeric_limits<double>::quiet_NaN()
                                             : (depth - o.z()) / dir.z();
        }
        // |o + t·dir| = depth with |dir| = 1: the far root (the ray leaves the sphere there).
        const double b = o.dot(dir), c = o.squaredNorm() - depth * depth;
        const double disc = b * b - c;
        return disc < 0 ? std::numeric_limits<double>::quiet_NaN() : -b + std::sqrt(disc);
    }
};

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

bool RayRenderer::Impl::shade(const ViewContext& ctx, const TileCameras& tile, TraceCounts& counts,
                              const Vec2d& px, double pixel_angle, bool own_hits,
                              Shaded& out) const {
    thread_local std::vector<CameraHit> hits;
    Vec3d d;
    traceRay(ctx, tile, px, d, hits, counts, own_hits);
    if (hits.empty()) return false;
    double sum[3] = {0, 0, 0}, flag_sum = 0, t_sum = 0, w_sum = 0, colour_sum = 0;
    for (CameraHit& h : hits) {
        float rgb[3], flag = 0;
        const float confidence = sampleHit(ctx, h, d, rgb, &flag);
        const SampleWeights w = weightsOf(ctx, h, d, pixel_angle, confidence);
        for (int k = 0; k < 3; ++k) sum[k] += w.colour * rgb[k];
        flag_sum += w.colour * flag;
        colour_sum += w.colour;
        t_sum += w.depth * h.t;
        w_sum += w.depth;
    }
    const bool planar = ctx.view.projection == Projection::Perspective;
    for (int k = 0; k < 3; ++k) out.rgb[k] = sum[k] / colour_sum;
    out.flag = flag_sum / colour_sum;
    out.depth = (t_sum / w_sum) * (planar ? d.dot(ctx.view.axis()) : 1.0);
    out.weight = w_sum;
    return true;
}

bool RayRenderer::Impl::shadeCentre(const ViewContext& ctx, const TileCameras& tile,
                                    TraceCounts& counts, int x, int y, Film& film,
                                    std::size_t p) const {
    Shaded s;
    if (!shade(ctx, tile, counts, {x + 0.5, y + 0.5}, ctx.pixelAngleAt(x, y), false, s)) {
        film.holes[p] = 1;
        return false;
    }
    for (int k = 0; k < 3; ++k) film.rgb.pixels[3 * p + k] = float(s.rgb[k]);
    if (has_flags) film.flag.pixels[p] = float(s.flag);
    film.depth.pixels[p] = float(s.depth);
    film.weight.pixels[p] = float(s.weight);
    return true;
}

Film RayRenderer::Impl::centrePass(const ViewContext& ctx,
                                   const std::vector<std::uint8_t>* mask) const {
    const Camera& view = ctx.view;
    Film film(view.width, view.height);
    if (has_flags) film.flag = Image(view.width, view.height, 1);
    if (mask) {
        for (std::size_t p = 0; p < film.holes.size(); ++p) film.holes[p] = !(*mask)[p];
    }
    forEachPixel(ctx, mask, [&](int x, int y, const TileCameras& tile, TraceCounts& counts) {
        (void)shadeCentre(ctx, tile, counts, x, y, film, std::size_t(y) * view.width + x);
    });
    return film;
}

bool RayRenderer::Impl::stratifiedColour(const ViewContext& ctx, const TileCameras& tile,
                                         TraceCounts& counts, int x, int y, int n,
                                         double* rgb) const {
    // Each ray stands for its stratum: a footprint 1/n of the pixel's.
    const double angle = ctx.pixelAngleAt(x, y) / n;
    double sum[3] = {0, 0, 0};
    int samples = 0;
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            Shaded s;
            if (!shade(ctx, tile, counts, {x + (i + 0.5) / n, y + (j + 0.5) / n}, angle, true, s))
                continue;
            for (int k = 0; k < 3; ++k) sum[k] += s.rgb[k];
            ++samples;
        }
    }
    if (samples == 0) return false;
    for (int k = 0; k < 3; ++k) rgb[k] = sum[k] / samples;
    return true;
}

void RayRenderer::Impl::stratifiedEdgePass(const ViewContext& ctx, Film& film,
                                           const std::vector<std::uint8_t>* mask, int n) const {
    const Camera& view = ctx.view;
    const Image& centre_depth = film.depth;  // only colour is rewritten below
    const float threshold = settings.surfels.edge_threshold;
    forEachPixel(ctx, mask, [&](int x, int y, const TileCameras& tile, TraceCounts& counts) {
        const std::size_t p = std::size_t(y) * view.width + x;
        if (film.holes[p] || !touchesDepthEdge(centre_depth, x, y, threshold)) return;
        double rgb[3];
        if (!stratifiedColour(ctx, tile, counts, x, y, n, rgb)) return;
        for (int k = 0; k < 3; ++k) film.rgb.pixels[3 * p + k] = float(rgb[k]);
    });
}

void RayRenderer::Impl::subpixelEdgePass(const Camera& view, Film& film,
                                         const std::vector<std::uint8_t>* mask) const {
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
    Film sub(fw, fh);
    if (has_flags) sub.flag = Image(fw, fh, 1);
    thread_local TileCameras cams;
    selectTileCameras(fine_ctx, fx0, fy0, fx0 + fw, fy0 + fh, cams);
    TraceCounts counts;
    // Centre rays of the band's sub-pixels; outside the band a sub-pixel takes its pixel's
    // depth, so that the band's rim is no edge.
    for (int j = 0; j < fh; ++j) {
        for (int i = 0; i < fw; ++i) {
            const int x = rx0 + i / s, y = ry0 + j / s;
            const std::size_t q = std::size_t(j) * fw + i;
            if (in_band(x, y)) {
                (void)shadeCentre(fine_ctx, cams, counts, fx0 + i, fy0 + j, sub, q);
            } else {
                sub.holes[q] = 1;
                sub.depth.pixels[q] = film.depth.at(x, y);
            }
        }
    }
    // A view pixel keeps at least n × n stratified rays: ⌈n / s⌉ per axis in each sub-pixel on an
    // edge of the sub-pixels' depth.
    const int n = (settings.edge_samples_per_axis + s - 1) / s;
    const float threshold = settings.surfels.edge_threshold;
    for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
            if (!in_band(x, y)) continue;
            double rgb[3] = {0, 0, 0}, flag = 0;
            int hits = 0;
            for (int j = (y - ry0) * s; j < (y - ry0 + 1) * s; ++j) {
                for (int i = (x - rx0) * s; i < (x - rx0 + 1) * s; ++i) {
                    const std::size_t q = std::size_t(j) * fw + i;
                    if (sub.holes[q]) continue;
                    double colour[3];
                    if (touchesDepthEdge(sub.depth, i, j, threshold) &&
                        stratifiedColour(fine_ctx, cams, counts, fx0 + i, fy0 + j, n, colour)) {
                        for (int k = 0; k < 3; ++k) rgb[k] += colour[k];
                    } else {
                        for (int k = 0; k < 3; ++k) rgb[k] += sub.rgb.pixels[3 * q + k];
                    }
                    if (has_flags) flag += sub.flag.pixels[q];
                    ++hits;
                }
            }
            if (hits == 0) continue;
            const std::size_t p = std::size_t(y) * width + x;
            for (int k = 0; k < 3; ++k) film.rgb.pixels[3 * p + k] = float(rgb[k] / hits);
            if (has_flags) film.flag.pixels[p] = float(flag / hits);
        }
    }
    addCounts(counts);
}

Film RayRenderer::Impl::render(const Camera& view, const std::vector<std::uint8_t>* mask) const {
    const ViewContext ctx = begin(view);
    // The ray through each pixel centre gives colour, flag, depth and weight.
    Film film = centrePass(ctx, mask);
    // Where the view's own depth has an edge, colour is the mean of n × n stratified rays, so
    // that the pixel mixes both surfaces by coverage as a camera's pixel does. Each camera
    // contributes its own first hit there: the blend then follows the cameras' average
    // silhouette, where the z-band would follow their union and grow the near surface. Depth
    // stays that of the centre ray, never a mix of two surfaces.
    if (settings.edge_subdivision > 1) {
        subpixelEdgePass(view, film, mask);
    } else if (settings.edge_samples_per_axis > 1) {
        stratifiedEdgePass(ctx, film, mask, settings.edge_samples_per_axis);
    }
    return film;
}

std::size_t RayRenderer::traceOnly(const Camera& view) const {
    const Impl& impl = *m_impl;
    std::atomic<std::size_t> hit_count{0};
    // The same first-hit queries as render(): the centre rays, then the edge pixels' rays.
    const auto trace_centres = [&](const Impl::ViewContext& ctx,
                                   const std::vector<std::uint8_t>* mask, Film& film) {
        const bool planar = ctx.view.projection == Projection::Perspective;
        std::fill(film.holes.begin(), film.holes.end(), 1);
        impl.forEachPixel(
            ctx, mask, [&](int x, int y, const Impl::TileCameras& tile, TraceCounts& counts) {
                const std::size_t p = std::size_t(y) * ctx.view.width + x;
                thread_local std::vector<CameraHit> hits;
                Vec3d d;
                impl.traceRay(ctx, tile, {x + 0.5, y + 0.5}, d, hits, counts);
                for (const CameraHit& h : hits) {
                    const float z = h.t * float(planar ? d.dot(ctx.view.axis()) : 1.0);
                    film.depth.at(x, y) = std::max(film.depth.at(x, y), z);
                    film.holes[p] = 0;
                }
                hit_count.fetch_add(hits.size(), std::memory_order_relaxed);
            });
    };
    const float threshold = impl.settings.surfels.edge_threshold;
    const auto trace_edges = [&](const Impl::ViewContext& ctx, const Film& film,
                                 const std::vector<std::uint8_t>* mask, int n) {
        impl.forEachPixel(
            ctx, mask, [&](int x, int y, const Impl::TileCameras& tile, TraceCounts& counts) {
                const std::size_t p = std::size_t(y) * ctx.view.width + x;
                if (film.holes[p] || !touchesDepthEdge(film.depth, x, y, threshold)) return;
                thread_local std::vector<CameraHit> hits;
                Vec3d d;
                for (int j = 0; j < n; ++j) {
                    for (int i = 0; i < n; ++i) {
                        impl.traceRay(ctx, tile, {x + (i + 0.5) / n, y + (j + 0.5) / n}, d, hits,
                                      counts, true);
                        hit_count.fetch_add(hits.size(), std::memory_order_relaxed);
                    }
                }
            });
    };
    const Impl::ViewContext ctx = impl.begin(view);
    Film film(view.width, view.height);
    trace_centres(ctx, nullptr, film);
    const int n = impl.settings.edge_samples_per_axis;
    const int s = impl.settings.edge_subdivision;
    if (s <= 1) {
        if (n > 1) trace_edges(ctx, film, nullptr, n);
        return hit_count.load();
    }
    const std::vector<std::uint8_t> band = edgeBand(film.depth, film.holes, threshold);
    const Camera fine = subdivided(view, s);
    const std::vector<std::uint8_t> fine_mask = subpixelMask(band, view.width, fine);
    const Impl::ViewContext fine_ctx = impl.begin(fine);
    Film sub(fine.width, fine.height);
    trace_centres(fine_ctx, &fine_mask, sub);
    fillOutsideMask(sub.depth, fine_mask, film.depth, s);
    trace_edges(fine_ctx, sub, &fine_mask, (n + s - 1) / s);
    return hit_count.load();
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
