// The auto radius: the base factor × the rig's spacing, raised until every sampled ray of the
// views crosses some camera's disk.

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>

#include "odibr/disk_window.h"
#include "odibr/lightfield.h"

namespace odibr {

double baseRadiusFactor(Falloff falloff) {
    return falloff == Falloff::Gaussian ? 4.5 : 3.2;
}

RadiusChoice chooseAutoRadius(const std::vector<Camera>& inputs, const std::vector<Camera>& views,
                              Falloff falloff, int samples_per_axis) {
    RadiusChoice choice;
    choice.spacing = medianNeighbourSpacing(inputs);
    choice.base = baseRadiusFactor(falloff) * choice.spacing;

    struct Need {
        double radius = 0;
        std::size_t rays = 0, unseen = 0;
    };
    for (const Camera& view : views) {
        const int nx = std::min(samples_per_axis, view.width);
        const int ny = std::min(samples_per_axis, view.height);
        const Need need = tbb::parallel_reduce(
            tbb::blocked_range<int>(0, nx * ny), Need{},
            [&](const tbb::blocked_range<int>& range, Need acc) {
                for (int k = range.begin(); k < range.end(); ++k) {
                    const Vec2d px((k % nx + 0.5) * view.width / nx,
                                   (k / nx + 0.5) * view.height / ny);
                    const Vec3d d = view.rayDirection(px);
                    double best = std::numeric_limits<double>::infinity();
                    for (const Camera& in : inputs) {
                        if (!in.seesDirection(d)) continue;
                        best = std::min(best, windowDistance(view.C, d, in.C, in.windowAxis()));
                    }
                    ++acc.rays;
                    if (std::isfinite(best)) {
                        acc.radius = std::max(acc.radius, best);
                    } else {
                        ++acc.unseen;
                    }
                }
                return acc;
            },
            [](Need a, const Need& b) {
                a.radius = std::max(a.radius, b.radius);
                a.rays += b.rays;
                a.unseen += b.unseen;
                return a;
            });
        choice.needed = std::max(choice.needed, need.radius);
        choice.sampled_rays += need.rays;
        choice.unseen_rays += need.unseen;
    }
    // A small margin so that the sampled worst ray is not exactly on a disk's rim, and a floor
    // so that a single camera seen from its own centre still has a well-defined window.
    choice.radius = std::max({choice.base, choice.needed * 1.02, 1e-6});
    return choice;
}

}  // namespace odibr
