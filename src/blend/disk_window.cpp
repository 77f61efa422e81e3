#include "odibr/disk_window.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>

#include "odibr/error.h"
#include "odibr/lightfield.h"

namespace odibr {

Falloff parseFalloff(const std::string& name) {
    if (name == "gaussian") return Falloff::Gaussian;
    if (name == "linear") return Falloff::Linear;
    throw Error("", "--falloff", name, "expected gaussian or linear");
}

const char* falloffName(Falloff falloff) {
    return falloff == Falloff::Gaussian ? "gaussian" : "linear";
}

double viewHalfAngle(const Camera& view) {
    if (view.projection == Projection::Equirectangular) return kPi;
    // The widest ray lies on the border (also with distortion, which is monotonic in radius
    // over any sensible field of view); sample the border densely and add a pixel's margin.
    const Vec3d axis(0, 0, 1);
    double widest = 0;
    const int steps = 64;
    for (int i = 0; i <= steps; ++i) {
        const double t = double(i) / steps;
        for (const Vec2d& px : {Vec2d(t * view.width, 0), Vec2d(t * view.width, view.height),
                               Vec2d(0, t * view.height), Vec2d(view.width, t * view.height)}) {
            const Vec3d d = view.directionCamera(px).normalized();
            widest = std::max(widest, std::acos(std::clamp(d.dot(axis), -1.0, 1.0)));
        }
    }
    const double pixel = 2.0 / std::min(view.fx, view.fy);
    return std::min(kPi, widest + pixel + 1e-3);
}

std::vector<int> camerasWithinWindow(const Camera& view, const std::vector<Camera>& inputs,
                                     double radius) {
    const double view_half = viewHalfAngle(view);
    const Vec3d view_axis = view.axis();
    const auto angle = [](const Vec3d& a, const Vec3d& b) {
        return std::acos(std::clamp(a.dot(b), -1.0, 1.0));
    };
    std::vector<int> active;
    for (int i = 0; i < int(inputs.size()); ++i) {
        const Camera& in = inputs[i];
        // Some ray must run the way the camera looks (dot(d, a) > 0).
        if (angle(view_axis, in.axis()) >= kPi / 2 + view_half) continue;
        const Vec3d to_centre = in.C - view.C;
        const double distance = to_centre.norm();
        if (distance > radius) {
            // Lines through the disk lie within asin(R / distance) of the line to C, taken
            // either way along it (the crossing may lie behind the view centre).
            const Vec3d u = to_centre / distance;
            const double cone = std::asin(radius / distance);
            if (angle(view_axis, u) > view_half + cone && angle(view_axis, -u) > view_half + cone)
                continue;
        }
        active.push_back(i);
    }
    return active;
}

double baseRadiusFactor(Falloff falloff) { return falloff == Falloff::Gaussian ? 0.75 : 0.625; }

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
                        best = std::min(best, windowDistance(view.C, d, in.C, in.axis()));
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
