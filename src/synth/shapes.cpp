// Analytic ray intersection of the synthetic primitives.

#include <cmath>
#include <limits>

#include "odibr/synth.h"

namespace odibr {
namespace {

using Hit = std::optional<ShapeHit>;

Hit intersectQuad(const Quad& q, const Vec3d& o, const Vec3d& d, double t_max) {
    const Vec3d n = q.edge_u.cross(q.edge_v);
    const double denom = n.dot(d);
    if (denom == 0) return std::nullopt;
    const double t = n.dot(q.corner - o) / denom;
    if (!(t > 0 && t < t_max)) return std::nullopt;
    // With p = s·u + r·v and n = u × v: (p × v)·n = s·|n|², (u × p)·n = r·|n|².
    const Vec3d p = o + t * d - q.corner;
    const double nn = n.squaredNorm();
    const double s = p.cross(q.edge_v).dot(n) / nn, r = q.edge_u.cross(p).dot(n) / nn;
    if (s < 0 || s > 1 || r < 0 || r > 1) return std::nullopt;
    return ShapeHit{t, n.normalized()};
}

Hit intersectBox(const Box& b, const Vec3d& o, const Vec3d& d, double t_max) {
    double t_in = -std::numeric_limits<double>::infinity();
    double t_out = std::numeric_limits<double>::infinity();
    int axis_in = 0, axis_out = 0;
    for (int i = 0; i < 3; ++i) {
        if (d[i] == 0) {
            if (o[i] < b.lo[i] || o[i] > b.hi[i]) return std::nullopt;
            continue;
        }
        double t0 = (b.lo[i] - o[i]) / d[i], t1 = (b.hi[i] - o[i]) / d[i];
        if (t0 > t1) std::swap(t0, t1);
        if (t0 > t_in) t_in = t0, axis_in = i;
        if (t1 < t_out) t_out = t1, axis_out = i;
    }
    if (t_in > t_out) return std::nullopt;
    // From outside the ray enters through axis_in's face; from inside it leaves through
    // axis_out's.
    if (t_in > 0) {
        if (t_in >= t_max) return std::nullopt;
        return ShapeHit{t_in, -std::copysign(1.0, d[axis_in]) * Vec3d::Unit(axis_in)};
    }
    if (t_out > 0 && t_out < t_max) {
        return ShapeHit{t_out, std::copysign(1.0, d[axis_out]) * Vec3d::Unit(axis_out)};
    }
    return std::nullopt;
}

Hit intersectSphere(const Sphere& s, const Vec3d& o, const Vec3d& d, double t_max) {
    const Vec3d oc = o - s.centre;
    const double b = oc.dot(d), c = oc.squaredNorm() - s.radius * s.radius;
    const double disc = b * b - c;
    if (disc < 0) return std::nullopt;
    // The two roots as q and c/q: no cancellation when one root is tiny.
    const double q = b > 0 ? -b - std::sqrt(disc) : -b + std::sqrt(disc);
    if (q == 0) return std::nullopt;
    double t0 = q, t1 = c / q;
    if (t0 > t1) std::swap(t0, t1);
    const double t = t0 > 0 ? t0 : t1;
    if (!(t > 0 && t < t_max)) return std::nullopt;
    return ShapeHit{t, (oc + t * d) / s.radius};
}

Hit intersectCylinder(const Cylinder& cyl, const Vec3d& o, const Vec3d& d, double t_max) {
    Hit best;
    auto consider = [&](double t, const Vec3d& normal) {
        if (t > 0 && t < t_max) {
            best = ShapeHit{t, normal};
            t_max = t;
        }
    };
    const Vec3d oc = o - cyl.base;
    const double a = d.x() * d.x() + d.y() * d.y();
    if (a > 0) {
        const double b = oc.x() * d.x() + oc.y() * d.y();
        const double c = oc.x() * oc.x() + oc.y() * oc.y() - cyl.radius * cyl.radius;
        const double disc = b * b - a * c;
        if (disc >= 0) {
            for (double sign : {-1.0, 1.0}) {
                const double t = (-b + sign * std::sqrt(disc)) / a;
                const Vec3d p = oc + t * d;
                if (p.z() >= 0 && p.z() <= cyl.height) {
                    consider(t, Vec3d(p.x(), p.y(), 0) / cyl.radius);
                }
            }
        }
    }
    if (d.z() != 0) {
        for (double z : {0.0, cyl.height}) {
            const double t = (z - oc.z()) / d.z();
            const Vec3d p = oc + t * d;
            if (p.x() * p.x() + p.y() * p.y() <= cyl.radius * cyl.radius) {
                consider(t, z == 0 ? Vec3d(-Vec3d::UnitZ()) : Vec3d::UnitZ());
            }
        }
    }
    return best;
}

}  // namespace

std::optional<ShapeHit> intersect(const Shape& shape, const Vec3d& origin, const Vec3d& dir,
                                  double t_max) {
    struct Visitor {
        const Vec3d &o, &d;
        double t_max;
        Hit operator()(const Quad& s) const { return intersectQuad(s, o, d, t_max); }
        Hit operator()(const Box& s) const { return intersectBox(s, o, d, t_max); }
        Hit operator()(const Sphere& s) const { return intersectSphere(s, o, d, t_max); }
        Hit operator()(const Cylinder& s) const { return intersectCylinder(s, o, d, t_max); }
    };
    return std::visit(Visitor{origin, dir, t_max}, shape);
}

}  // namespace odibr
