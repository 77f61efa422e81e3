// Tracing rays through a synthetic scene: the nearest hit by a linear scan (scenes hold a
// handful of primitives) and shading with mirror reflections.

#include <algorithm>
#include <limits>

#include "odibr/synth.h"

namespace odibr {

std::optional<SynthScene::Hit> SynthScene::intersect(const Vec3d& origin, const Vec3d& dir,
                                                     const SynthObject* skip) const {
    std::optional<Hit> best;
    for (const SynthObject& object : objects) {
        if (&object == skip) continue;
        const double t_max = best ? best->t : std::numeric_limits<double>::infinity();
        const auto hit = odibr::intersect(object.shape, origin, dir, t_max);
        if (hit) best = Hit{hit->t, hit->normal, &object};
    }
    if (best && best->normal.dot(dir) > 0) best->normal = -best->normal;
    return best;
}

SynthScene::Path SynthScene::trace(const Vec3d& origin, const Vec3d& dir) const {
    Path path;
    Vec3d o = origin, d = dir;
    const SynthObject* skip = nullptr;
    for (int bounce = 0; bounce <= max_bounces; ++bounce) {
        const auto hit = intersect(o, d, skip);
        if (!hit) return path;
        path.length += hit->t;
        const Vec3d p = o + hit->t * d;
        const Material& m = hit->object->material;
        if (m.mirror > 0) {
            ++path.mirrors;
            path.weight *= m.mirror;
            o = p;
            d = d - 2 * d.dot(hit->normal) * hit->normal;
            skip = hit->object;  // a convex mirror cannot see itself
            continue;
        }
        path.surface = hit->object;
        path.point = p;
        path.normal = hit->normal;
        return path;
    }
    return path;
}

Vec3d SynthScene::radiance(const Vec3d& origin, const Vec3d& dir) const {
    const Path path = trace(origin, dir);
    if (!path.surface) return Vec3d::Zero();
    const double shade = ambient + (1 - ambient) * std::max(0.0, path.normal.dot(light));
    return path.weight.cwiseProduct(albedoAt(path.surface->material.texture, path.point)) * shade;
}

}  // namespace odibr
