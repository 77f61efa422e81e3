#pragma once
// The ray renderer's stages, a file each (ray_renderer.h says what the renderer does):
//   ray_renderer.cpp    a view and its tiles: each tile's candidate cameras, the passes of a view
//   ray_visibility.cpp  the surface each ray of a tile meets in each of its active cameras: the
//                       strongest traced, the others gathered from their depth maps, camera by
//                       camera over the tile's rays
//   ray_sampling.cpp    each camera's colour at the kept hits, camera by camera, and the blend
//                       of each ray
//   ray_edge_band.cpp   the depth-edge band: stratified own-hit rays, at pixel or sub-pixel scale
// A tile's rays go through the stages together: what one camera's depth map, discs and colours
// give is looked up for all of them while that camera's data is in cache.

#include <tbb/parallel_for.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "embree_scene.h"
#include "odibr/blend.h"
#include "odibr/disk_window.h"
#include "odibr/interrupt.h"
#include "ray/ray_renderer.h"
#include "scene_cache.h"

namespace odibr {
namespace ray {

// Active cameras below this fraction of a ray's strongest weight are not traced (no loss on
// the classroom rig, 18 % fewer queries).
constexpr float kMinRelativeWeight = 0.1f;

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
    std::size_t kept = 0;         // hits blended
};

struct CameraHit {
    float t;
    float weight;
    int slot;
    unsigned surfel;
};

// The angular size of a pixel (its diagonal), for the footprint of a view pixel on a surface.
[[nodiscard]] double pixelAngle(const Camera& view, int x, int y);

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
    // False: which surfaces the rays meet, without colour (RayRenderer::traceOnly); a film's
    // depth is then the window-weighted mean of the kept hits'.
    bool sample = true;

    [[nodiscard]] double pixelAngleAt(int x, int y) const {
        return row_pixel_angles.empty() ? pixelAngle(view, x, y) : row_pixel_angles[y];
    }
};

// The cameras some ray of a tile may activate: indices into the view's scene list, and their
// windows (aligned).
struct TileCameras {
    std::vector<int> slots;
    std::vector<int> ranks;  // name ranks
    WindowsFromCentre windows;
};

struct Pixel {
    int x, y;
};

// A ray of a tile: a continuous pixel position of the view, and the angle of the footprint it
// stands for.
struct TileRay {
    Vec2d px;
    double pixel_angle;
};

// What a ray saw: the blend of its kept hits (none: a hole).
struct Shaded {
    bool hit = false;
    double rgb[3] = {0, 0, 0}, flag = 0, depth = 0, weight = 0;
};

// One active camera of one ray of a tile, from its visibility to its share of the blend.
struct RayCamera {
    enum State : std::uint8_t { kMiss, kHit, kUnknown };
    ActiveCamera a;
    std::uint32_t ray;  // index among the tile's rays
    State state;
    CameraHit hit;
    float rgb[3], flag;
    SampleWeights w;
};

// A ray of a tile on its way through the stages.
struct RayState {
    Vec3d d;  // unit direction, world space
    Vec3f df;
    float t_min;  // the nearest hit so far
    // Its cameras: RayCamera entries [first, first + count), heaviest first; those before
    // `next` are the ones traced first.
    std::uint32_t first, count, next;
};

// The working arrays of a tile's rays (one per thread, reused tile after tile).
struct TileWork {
    std::vector<RayState> rays;
    std::vector<RayCamera> cameras;
    std::vector<std::vector<std::uint32_t>> by_slot;  // RayCamera entries per camera slot
    std::vector<ActiveCamera> active;
    std::vector<float> squared_distances;
};

}  // namespace ray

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
    mutable std::atomic<std::size_t> rays{0}, camera_rays{0}, queries{0}, gathered{0}, kept{0};
    bool has_flags = false;  // some input carries View::flag

    Impl(std::shared_ptr<const LightField> lf, const RaySettings& s);

    // --- ray_renderer.cpp: a view and its tiles

    // The film of a view, of only the pixels `mask` marks when it is given.
    [[nodiscard]] Film render(const Camera& view, const std::vector<std::uint8_t>* mask,
                              bool sample = true) const;
    [[nodiscard]] ray::ViewContext begin(const Camera& view) const;
    // The pixel-centre rays of a view (of the pixels `mask` marks when it is given).
    [[nodiscard]] Film centrePass(const ray::ViewContext& ctx,
                                  const std::vector<std::uint8_t>* mask) const;

    // Calls per_tile(x0, y0, x1, y1, tile, counts) for every tile [x0, x1) × [y0, y1) with a
    // pixel `mask` marks (every tile without a mask), in parallel, with its candidate cameras.
    template <typename PerTile>
    void forEachTile(const ray::ViewContext& ctx, const std::vector<std::uint8_t>* mask,
                     PerTile&& per_tile) const {
        const Camera& view = ctx.view;
        const int ts = settings.tile_size;
        const int tiles_x = (view.width + ts - 1) / ts, tiles_y = (view.height + ts - 1) / ts;
        tbb::parallel_for(0, tiles_x * tiles_y, [&](int tile_index) {
            throwIfInterrupted();  // an exception cancels the remaining tiles
            const int x0 = (tile_index % tiles_x) * ts, y0 = (tile_index / tiles_x) * ts;
            const int x1 = std::min(x0 + ts, view.width), y1 = std::min(y0 + ts, view.height);
            bool any = !mask;
            for (int y = y0; y < y1 && !any; ++y) {
                for (int x = x0; x < x1 && !any; ++x) {
                    any = (*mask)[std::size_t(y) * view.width + x];
                }
            }
            if (!any) return;
            thread_local ray::TileCameras tile;
            selectTileCameras(ctx, x0, y0, x1, y1, tile);
            ray::TraceCounts counts;
            per_tile(x0, y0, x1, y1, tile, counts);
            addCounts(counts);
        });
    }
    // The cameras whose windows some ray of the pixel rectangle [x0, x1) × [y0, y1) may cross.
    void selectTileCameras(const ray::ViewContext& ctx, int x0, int y0, int x1, int y1,
                           ray::TileCameras& tile) const;
    void addCounts(const ray::TraceCounts& counts) const;

    // --- ray_visibility.cpp: which surface each ray meets in each active camera

    // Appends the active cameras of the ray along df (by the disk window), heaviest first.
    void appendActiveCameras(const ray::TileCameras& tile, const Vec3f& df,
                             ray::TileWork& work) const;
    // The hits of a tile's rays: per ray its active cameras and their first hits within the
    // z-band of the nearest; with `own_hits` an active camera also keeps a farther first hit
    // when its own image sees past the nearest. Unless the settings ask for exact traces, each
    // ray traces its strongest cameras only, and the others' hits are gathered at the surface
    // those found (gatherHit), camera by camera over the rays; a camera traces after all where
    // its depth map cannot tell. Leaves work.cameras' states kHit for the kept hits.
    void findHits(const ray::ViewContext& ctx, const ray::TileCameras& tile,
                  ray::TraceCounts& counts, const std::vector<ray::TileRay>& rays, bool own_hits,
                  ray::TileWork& work) const;
    enum class Gathered { Hit, Miss, Unknown };
    [[nodiscard]] Gathered gatherHit(const ray::ViewContext& ctx, const ray::ActiveCamera& a,
                                     const Vec3d& d, const Vec3f& df, float t, bool own_hits,
                                     ray::CameraHit& out) const;
    // Whether camera c's own depth map shows something behind a point (so that its farther
    // hit is a real disagreement about a silhouette, not a point the camera never saw).
    [[nodiscard]] bool seesPast(int c, const Vec3d& point) const;

    // --- ray_sampling.cpp: colour at the hits, and the blend

    // The blend of each of a tile's rays (findHits, then every kept hit's colour sample camera
    // by camera, then per ray the sum in its own camera order).
    void shadeRays(const ray::ViewContext& ctx, const ray::TileCameras& tile,
                   ray::TraceCounts& counts, const std::vector<ray::TileRay>& rays, bool own_hits,
                   std::vector<ray::Shaded>& out) const;
    // Colour of camera `slot` at a hit, and the hit moved onto that camera's depth map; the
    // returned colour confidence is in [0, 1].
    float sampleHit(const ray::ViewContext& ctx, ray::CameraHit& hit, const Vec3d& d, float* rgb,
                    float* flag) const;
    // The blending weights of a hit (blend.h), the detail from the view pixel's footprint on
    // the surfel against the camera pixel's (the surfel radius).
    [[nodiscard]] SampleWeights weightsOf(const ray::ViewContext& ctx, const ray::CameraHit& hit,
                                          const Vec3d& d, double pixel_angle,
                                          float confidence) const;

    // --- ray_edge_band.cpp: the depth-edge band

    // The colour of the film's pixels on its own depth edges from n × n stratified rays.
    void stratifiedEdgePass(const ray::ViewContext& ctx, Film& film,
                            const std::vector<std::uint8_t>* mask, int n) const;
    // The colour of the film's edge band from s × s sub-pixels: edges are decided on the
    // sub-pixels' depth and each sub-pixel's colour weights its own, smaller footprint. The
    // sub-pixels are held one tile of the view at a time.
    void subpixelEdgePass(const ray::ViewContext& ctx, Film& film,
                          const std::vector<std::uint8_t>* mask) const;
    // subpixelEdgePass on the band pixels of one tile [x0, x1) × [y0, y1).
    void subpixelTile(const ray::ViewContext& fine_ctx, int s, int x0, int y0, int x1, int y1,
                      const std::vector<std::uint8_t>& band, Film& film) const;
    // The mean colour of n × n stratified own-hit rays through each of the view pixels `pixels`
    // (x, y); has[i] says whether any of pixel i's rays hit.
    void stratifiedColours(const ray::ViewContext& ctx, const ray::TileCameras& tile,
                           ray::TraceCounts& counts, const std::vector<ray::Pixel>& pixels, int n,
                           std::vector<Vec3d>& rgb, std::vector<std::uint8_t>& has) const;
};

}  // namespace odibr
