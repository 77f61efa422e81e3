// The ray renderer's visibility stage: for each ray of a tile, its active cameras and the first
// hit in each. The strongest cameras are traced ray by ray; the others' hits are gathered from
// their depth maps camera by camera over all of the tile's rays, and traced only where a depth
// map cannot tell.

#include <algorithm>
#include <cmath>
#include <limits>

#include "ray/ray_renderer_impl.h"

namespace odibr {

using namespace ray;

void RayRenderer::Impl::appendActiveCameras(const TileCameras& tile, const Vec3f& df,
                                            TileWork& work) const {
    std::vector<ActiveCamera>& active = work.active;
    work.squared_distances.resize(tile.slots.size());
    tile.windows.squaredDistances(df, work.squared_distances.data());
    active.clear();
    float strongest = 0;
    for (std::size_t i = 0; i < tile.slots.size(); ++i) {
        const float w = settings.blend.window.weightOfSquared(work.squared_distances[i]);
        if (w > 0) active.push_back({w, tile.slots[i], tile.ranks[i]});
        strongest = std::max(strongest, w);
    }
    // Cameras far weaker than the ray's strongest change its colour little but cost a full
    // trace each.
    const float floor = strongest * kMinRelativeWeight;
    active.erase(std::remove_if(active.begin(), active.end(),
                                [&](const ActiveCamera& a) { return a.weight < floor; }),
                 active.end());
    std::sort(active.begin(), active.end(), [](const ActiveCamera& a, const ActiveCamera& b) {
        return a.weight != b.weight ? a.weight > b.weight : a.rank < b.rank;
    });
}

void RayRenderer::Impl::findHits(const ViewContext& ctx, const TileCameras& tile,
                                 TraceCounts& counts, const std::vector<TileRay>& rays,
                                 bool own_hits, TileWork& work) const {
    work.rays.clear();
    work.cameras.clear();
    work.by_slot.resize(ctx.candidates.size());
    for (const int slot : tile.slots) work.by_slot[slot].clear();
    const float band = 1.0f + settings.blend.zband;
    const float infinity = std::numeric_limits<float>::infinity();
    // A trace searches up to the z-band of the ray's nearest hit so far (which Embree uses to
    // cull); on own-hit rays every camera's own first hit counts, however far.
    const auto trace = [&](RayState& ray, RayCamera& e) {
        SurfelScene::Hit hit;
        ++counts.queries;
        const float t_limit = own_hits || !(ray.t_min < infinity)
                                  ? infinity
                                  : std::nextafter(ray.t_min * band, infinity);
        e.state = RayCamera::kMiss;
        if (!ctx.scenes[e.a.slot]->intersect(ctx.origin_f, ray.df, t_limit, hit)) return;
        e.state = RayCamera::kHit;
        e.hit = {hit.t, e.a.weight, e.a.slot, hit.surfel};
        ray.t_min = std::min(ray.t_min, hit.t);
    };
    const auto besideEdge = [&](const CameraHit& h) {
        const SurfelSet& surfels = ctx.scenes[h.slot]->surfels();
        return (surfels.pixel_flags[surfels.pixel(h.surfel)] & kEdgePixel) != 0;
    };

    // Ray by ray: the active cameras, and the strongest traced, and any after them until one
    // hits; beside a depth edge of the first hit's camera (a thin or near surface it may have
    // missed) the next one too; on own-hit rays (where cameras disagree about silhouettes, which
    // a depth map cannot tell) all but a small share of the window weight.
    for (const TileRay& r : rays) {
        RayState ray;
        ray.d = ctx.view.rayDirection(r.px);
        ray.df = ray.d.cast<float>();
        ray.t_min = infinity;
        appendActiveCameras(tile, ray.df, work);
        ray.first = std::uint32_t(work.cameras.size());
        ray.count = std::uint32_t(work.active.size());
        const auto index = std::uint32_t(work.rays.size());
        float untraced = 0;
        for (const ActiveCamera& a : work.active) {
            work.cameras.push_back({a, index, RayCamera::kMiss, {}, {}, 0, {}});
            if (own_hits) untraced += a.weight;
        }
        const float gathered_share = kOwnHitGatheredShare * untraced;
        ++counts.rays;
        counts.camera_rays += ray.count;
        RayCamera* e = work.cameras.data() + ray.first;
        const CameraHit* first_hit = nullptr;
        ray.next = 0;
        while (ray.next < ray.count && (settings.exact || ray.next < ctx.traced_cameras ||
                                        !first_hit || (own_hits && untraced > gathered_share) ||
                                        (ray.next <= kTracedCameras && besideEdge(*first_hit)))) {
            untraced -= e[ray.next].a.weight;
            trace(ray, e[ray.next]);
            if (!first_hit && e[ray.next].state == RayCamera::kHit) first_hit = &e[ray.next].hit;
            ++ray.next;
        }
        for (std::uint32_t k = ray.next; k < ray.count; ++k) {
            work.by_slot[e[k].a.slot].push_back(ray.first + k);
        }
        work.rays.push_back(ray);
    }

    // Camera by camera: every ray's hit gathered at the surface its traces found.
    for (const int slot : tile.slots) {
        for (const std::uint32_t index : work.by_slot[slot]) {
            RayCamera& e = work.cameras[index];
            const RayState& ray = work.rays[e.ray];
            switch (gatherHit(ctx, e.a, ray.d, ray.df, ray.t_min, own_hits, e.hit)) {
                case Gathered::Hit:
                    e.state = RayCamera::kHit;
                    ++counts.gathered;
                    break;
                case Gathered::Miss:
                    e.state = RayCamera::kMiss;
                    ++counts.gathered;
                    break;
                case Gathered::Unknown:
                    e.state = RayCamera::kUnknown;
                    break;
            }
        }
        work.by_slot[slot].clear();
    }

    // Ray by ray: the traces its gathers left, then the hits it keeps, those within the z-band
    // of its nearest hit (and, on own-hit rays, a camera's farther hit where its own depth map
    // sees past the nearest).
    for (RayState& ray : work.rays) {
        RayCamera* e = work.cameras.data() + ray.first;
        for (std::uint32_t k = ray.next; k < ray.count; ++k) {
            if (e[k].state == RayCamera::kHit) ray.t_min = std::min(ray.t_min, e[k].hit.t);
        }
        for (std::uint32_t k = ray.next; k < ray.count; ++k) {
            if (e[k].state == RayCamera::kUnknown) trace(ray, e[k]);
        }
        const Vec3d nearest = ctx.view.C + double(ray.t_min) * ray.d;
        for (std::uint32_t k = 0; k < ray.count; ++k) {
            if (e[k].state != RayCamera::kHit) continue;
            const bool kept = withinZBand(e[k].hit.t, ray.t_min, settings.blend.zband) ||
                              (own_hits && seesPast(ctx.candidates[e[k].a.slot], nearest));
            if (!kept) e[k].state = RayCamera::kMiss;
        }
    }
}

// An active camera's first hit on the view ray d (df in float), taken from its depth map instead
// of its scene, given the nearest surface point the traced cameras found at t. The point projects
// into the camera onto a pixel that
//   - sees that same surface and touches no depth edge: the ray meets that pixel's disc (discs
//     cover their pixel's footprint) and nothing of this camera in front of it;
//   - lies outside the image, has no depth, or sees a nearer surface (the point is hidden from
//     the camera): the camera has no surface there, and a surface of its own in front of the
//     point would have been one of the traced cameras' too;
//   - sees a farther surface: no hit near the point either, but with `own_hits` the camera's own
//     farther hit counts, which only a trace finds;
//   - touches a depth edge: the camera's discs there are cut to the edge, so only a trace tells
//     whether the ray meets one.
RayRenderer::Impl::Gathered RayRenderer::Impl::gatherHit(const ViewContext& ctx,
                                                         const ActiveCamera& a, const Vec3d& d,
                                                         const Vec3f& df, float t, bool own_hits,
                                                         CameraHit& out) const {
    const int c = ctx.candidates[a.slot];
    const Camera& cam = cameras[c];
    const Vec3d p = ctx.view_centres[a.slot] + double(t) * (cam.R_wc.transpose() * d);
    const auto px = cam.projectCamera(p);
    if (!px) return Gathered::Miss;
    if (!cam.contains(*px)) {
        // Discs of the border pixels reach a little past the image.
        const bool near = px->x() > -kBorderReach && px->y() > -kBorderReach &&
                          px->x() < cam.width + kBorderReach && px->y() < cam.height + kBorderReach;
        return near ? Gathered::Unknown : Gathered::Miss;
    }
    const int x = int(px->x()), y = int(px->y());
    const std::size_t pixel = std::size_t(y) * cam.width + std::size_t(x);
    const SurfelSet& surfels = ctx.scenes[a.slot]->surfels();
    if (surfels.surfel_of_pixel[pixel] == kNoSurfel) return Gathered::Miss;
    const std::uint8_t flags = surfels.pixel_flags[pixel];
    if (flags & kEdgePixel) return Gathered::Unknown;
    // The disc a trace would meet first: the nearest of those within reach that the ray crosses
    // (neighbouring discs overlap, and on a slanted or curved surface one of them may lie in
    // front of the pixel's own): the pixels whose centre lies within the disc radius of the
    // point, along both axes.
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
    // The same surface: the pixel's depth agrees or, across a slanted pixel whose depth varies
    // more than that, the disc meets the ray at the point.
    const float seen = light_field.views[c].depth.pixels[pixel];
    const float depth = float(cam.depthOf(p));
    const float zband = settings.blend.zband;
    if (!sameSurface(seen, depth, zband) && !sameSurface(t_first, t, zband)) {
        return own_hits ? Gathered::Unknown : Gathered::Miss;
    }
    out = {t_first, a.weight, a.slot, first};
    return Gathered::Hit;
}

bool RayRenderer::Impl::seesPast(int c, const Vec3d& point) const {
    const Camera& cam = cameras[c];
    const Vec3d p = cam.toCamera(point);
    const auto px = cam.projectCamera(p);
    if (!px || !cam.contains(*px)) return false;
    const float z = light_field.views[c].depth.at(int(px->x()), int(px->y()));
    return z > 0 && !withinZBand(z, float(cam.depthOf(p)), settings.blend.zband);
}

}  // namespace odibr
