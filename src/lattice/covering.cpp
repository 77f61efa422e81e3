// Filling a volume with a covering arrangement: the spacing from the arrangement's k-covering
// radius, the points that can serve the volume, and those outside moved onto its surface.

#include <algorithm>
#include <cmath>
#include <limits>

#include "arrangement.h"
#include "odibr/error.h"
#include "odibr/kd_tree.h"
#include "odibr/lattice.h"

namespace odibr {

namespace {

// Keeping a few extra points costs nothing; losing one to rounding would break the guarantee.
constexpr double kKeepSlack = 1e-9;

// Calls visit(p) for every point of `set` (scaled, shifted by `origin`) in the box lo..hi.
template <typename Visit>
void forEachPointInBox(const PeriodicSet& set, const Vec3d& origin, const Vec3d& lo,
                       const Vec3d& hi, Visit&& visit) {
    // A planar set spans the XY plane: its third lattice direction is never stepped along.
    Mat3d basis = set.basis;
    if (set.dims == 2) basis.col(2) = Vec3d::UnitZ();
    const Mat3d inverse = basis.inverse();
    Vec3d n_lo = Vec3d::Constant(std::numeric_limits<double>::infinity()), n_hi = -n_lo;
    for (int c = 0; c < 8; ++c) {
        const Vec3d corner((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(),
                           (c & 4) ? hi.z() : lo.z());
        const Vec3d u = inverse * (corner - origin);
        n_lo = n_lo.cwiseMin(u);
        n_hi = n_hi.cwiseMax(u);
    }
    // Motif offsets lie within one cell of the lattice point they ride on.
    const Vec3d reach = Vec3d::Constant(2.0);
    Eigen::Array3d first = (n_lo - reach).array().floor();
    Eigen::Array3d last = (n_hi + reach).array().ceil();
    if (set.dims == 2) first.z() = last.z() = 0;
    const double cells = (last - first + 1).prod();
    if (!(cells * double(set.motif.size()) <= 64.0 * double(kMaxCoveringPoints))) {
        throw Error("", "max_dist", "",
                    "about " + std::to_string(std::llround(cells * double(set.motif.size()))) +
                        " cameras for this volume, more than the " +
                        std::to_string(kMaxCoveringPoints) + " a covering may hold; raise it");
    }
    const Eigen::Vector3i a = first.cast<int>(), b = last.cast<int>();
    for (int z = a.z(); z <= b.z(); ++z) {
        for (int y = a.y(); y <= b.y(); ++y) {
            for (int x = a.x(); x <= b.x(); ++x) {
                const Vec3d cell = origin + basis * Vec3d(x, y, z);
                for (const Vec3d& o : set.motif) {
                    const Vec3d p = cell + o;
                    if ((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all())
                        visit(p);
                }
            }
        }
    }
}

PeriodicSet scaled(const PeriodicSet& set, double scale) {
    PeriodicSet out = set;
    out.basis *= scale;
    for (Vec3d& o : out.motif) o *= scale;
    return out;
}

// The set's points (shifted by origin) within `keep` of the volume.
std::vector<Vec3d> pointsNear(const Volume& volume, const PeriodicSet& set, const Vec3d& origin,
                              double keep) {
    const Vec3d margin = volume.halfExtent() + Vec3d::Constant(keep);
    std::vector<Vec3d> points;
    forEachPointInBox(set, origin, volume.centre - margin, volume.centre + margin,
                      [&](const Vec3d& p) {
                          if (volume.distance(p) <= keep) points.push_back(p);
                          if (points.size() > kMaxCoveringPoints) {
                              throw Error("", "max_dist", "",
                                          "more than " + std::to_string(kMaxCoveringPoints) +
                                              " cameras for this volume; raise it");
                          }
                      });
    return points;
}

// Moves the points outside the volume onto its surface, unless that would land one on another
// point (moving brings a point closer to all of the volume, so the covering still holds).
std::size_t moveOntoSurface(const Volume& volume, double spacing, std::vector<Vec3d>& points) {
    std::vector<Vec3d> moved = points;
    std::vector<bool> outside(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        outside[i] = volume.distance(points[i]) > 0;
        if (outside[i]) moved[i] = volume.closestPoint(points[i]);
    }
    const KdTree tree(moved);
    std::size_t count = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (!outside[i]) continue;
        const auto near = tree.nearest(moved[i], 2);
        const bool crowded = near.size() == 2 && near[1].distance < 1e-6 * spacing;
        // Of two points that would meet, the one with the lower index stays where it was.
        if (crowded && int(i) < std::max(near[0].index, near[1].index)) continue;
        points[i] = moved[i];
        ++count;
    }
    return count;
}

void sortPoints(std::vector<Vec3d>& points) {
    std::sort(points.begin(), points.end(), [](const Vec3d& a, const Vec3d& b) {
        if (a.z() != b.z()) return a.z() < b.z();
        if (a.y() != b.y()) return a.y() < b.y();
        return a.x() < b.x();
    });
}

// Lattice translations tried for each volume; the one that needs the fewest points wins.
std::vector<Vec3d> trialShifts(int dims) {
    std::vector<Vec3d> shifts;
    constexpr int kSteps = 4;
    for (int a = 0; a < kSteps; ++a) {
        for (int b = 0; b < kSteps; ++b) {
            for (int c = 0; c < (dims == 3 ? kSteps : 1); ++c) {
                shifts.push_back(Vec3d(a, b, c) / kSteps);
            }
        }
    }
    return shifts;
}

Covering coverWithLattice(const Volume& volume, const CoveringSpec& spec) {
    const Arrangement& arrangement = bestArrangement(spec.lattice, spec.k);
    const double scale = spec.max_dist / arrangement.radius;
    const PeriodicSet set = scaled(arrangement.set, scale);
    const double keep = spec.max_dist * (1 + kKeepSlack);
    std::vector<Vec3d> best;
    for (const Vec3d& shift : trialShifts(3)) {
        std::vector<Vec3d> points =
            pointsNear(volume, set, volume.centre + set.basis * shift, keep);
        if (best.empty() || points.size() < best.size()) best = std::move(points);
    }
    Covering covering;
    covering.arrangement = arrangement.name;
    covering.spacing = set.nearestNeighbourDistance();
    covering.covering_radius = arrangement.radius * scale;
    covering.density = 1.0 / set.cellMeasure();
    covering.points = std::move(best);
    covering.moved = moveOntoSurface(volume, covering.spacing, covering.points);
    return covering;
}

// The thin axis of a volume, across which hex2d stacks its layers.
int thinAxis(const Volume& volume) {
    if (volume.shape != Volume::Shape::Box) return 2;
    int axis = 2;
    for (int i : {1, 0}) {
        if (volume.extent[i] < volume.extent[axis]) axis = i;
    }
    return axis;
}

// In-plane distance from (a, b) to the part of the volume whose height along the thin axis
// lies in [z0, z1] (relative to the centre), projected onto the layer plane.
double sectionDistance(const Volume& volume, int axis, double a, double b, double z0, double z1) {
    switch (volume.shape) {
        case Volume::Shape::Box: {
            const double ha = volume.extent[(axis + 1) % 3] / 2,
                         hb = volume.extent[(axis + 2) % 3] / 2;
            return std::hypot(std::max(std::abs(a) - ha, 0.0), std::max(std::abs(b) - hb, 0.0));
        }
        case Volume::Shape::Cylinder:
            return std::max(std::hypot(a, b) - volume.radius, 0.0);
        case Volume::Shape::Sphere: {
            const double zmin = z0 <= 0 && z1 >= 0 ? 0.0 : std::min(std::abs(z0), std::abs(z1));
            const double r = std::sqrt(std::max(volume.radius * volume.radius - zmin * zmin, 0.0));
            return std::max(std::hypot(a, b) - r, 0.0);
        }
    }
    return 0;
}

// hex2d: n layers of the planar arrangement across the thin axis, each inside the volume and
// covering the slab within half a layer step of it on its own.
std::vector<Vec3d> layeredPoints(const Volume& volume, const Arrangement& arrangement, int axis,
                                 int layers, double max_dist, double& in_plane_radius,
                                 PeriodicSet& set) {
    const Vec3d h = volume.halfExtent();
    const double thickness = 2 * h[axis], step = thickness / layers;
    in_plane_radius = std::sqrt(max_dist * max_dist - step * step / 4);
    set = scaled(arrangement.set, in_plane_radius / arrangement.radius);
    const double keep = in_plane_radius * (1 + kKeepSlack);
    const int ia = (axis + 1) % 3, ib = (axis + 2) % 3;
    std::vector<Vec3d> best;
    for (const Vec3d& shift : trialShifts(2)) {
        std::vector<Vec3d> points;
        const Vec3d origin = set.basis * shift;
        const Vec3d lo(-h[ia] - keep, -h[ib] - keep, 0), hi(h[ia] + keep, h[ib] + keep, 0);
        for (int layer = 0; layer < layers; ++layer) {
            const double z = -h[axis] + (layer + 0.5) * step;
            forEachPointInBox(set, origin, lo, hi, [&](const Vec3d& q) {
                if (sectionDistance(volume, axis, q.x(), q.y(), z - step / 2, z + step / 2) >
                    keep) {
                    return;
                }
                Vec3d p = volume.centre;
                p[ia] += q.x();
                p[ib] += q.y();
                p[axis] += z;
                points.push_back(p);
                if (points.size() > kMaxCoveringPoints) {
                    throw Error("", "max_dist", "",
                                "more than " + std::to_string(kMaxCoveringPoints) +
                                    " cameras for this volume; raise it");
                }
            });
        }
        if (best.empty() || points.size() < best.size()) best = std::move(points);
    }
    return best;
}

Covering coverWithLayers(const Volume& volume, const CoveringSpec& spec) {
    const Arrangement& arrangement = bestArrangement(LatticeType::Hex2d, spec.k);
    const int axis = thinAxis(volume);
    const double thickness = 2 * volume.halfExtent()[axis];
    // Layers must lie within max_dist of the slab they serve; about √3/2 · thickness / max_dist
    // layers need the fewest points in a large volume, so the counts around it are compared.
    const int fewest = int(std::floor(thickness / (2 * spec.max_dist))) + 1;
    const int ideal = int(std::lround(std::sqrt(3.0) / 2 * thickness / spec.max_dist));
    std::vector<int> tries;
    for (int n = fewest; n <= fewest + 2; ++n) tries.push_back(n);
    for (int n = ideal - 1; n <= ideal + 1; ++n) {
        if (n > fewest + 2) tries.push_back(n);
    }
    // Estimated counts first: only layer counts close to the best estimate are generated.
    const Vec3d h = volume.halfExtent();
    const double ha = h[(axis + 1) % 3], hb = h[(axis + 2) % 3];
    std::vector<std::pair<double, int>> estimates;
    for (const int layers : tries) {
        const double half_step = thickness / layers / 2;
        if (half_step >= spec.max_dist) continue;
        const double r2 = std::sqrt(spec.max_dist * spec.max_dist - half_step * half_step);
        const double cell = arrangement.set.cellMeasure() * std::pow(r2 / arrangement.radius, 2);
        estimates.emplace_back(layers * (2 * ha + 2 * r2) * (2 * hb + 2 * r2) / cell, layers);
    }
    std::sort(estimates.begin(), estimates.end());
    Covering covering;
    for (const auto& [estimate, layers] : estimates) {
        if (estimate > 1.25 * estimates.front().first) break;
        double radius = 0;
        PeriodicSet set;
        std::vector<Vec3d> points =
            layeredPoints(volume, arrangement, axis, layers, spec.max_dist, radius, set);
        if (!covering.points.empty() && points.size() >= covering.points.size()) continue;
        covering.points = std::move(points);
        const char* names[3] = {"X", "Y", "Z"};
        covering.arrangement = arrangement.name + ", " + std::to_string(layers) + " layer" +
                               (layers > 1 ? "s" : "") + " across " + names[axis];
        covering.spacing = set.nearestNeighbourDistance();
        covering.covering_radius = std::hypot(radius, thickness / layers / 2);
        covering.density = 1.0 / set.cellMeasure() / (thickness / layers);
    }
    covering.moved = moveOntoSurface(volume, covering.spacing, covering.points);
    return covering;
}

}  // namespace

LatticeType parseLattice(const std::string& text, const std::string& field) {
    if (text == "bcc") return LatticeType::Bcc;
    if (text == "fcc") return LatticeType::Fcc;
    if (text == "hcp") return LatticeType::Hcp;
    if (text == "hex2d") return LatticeType::Hex2d;
    throw Error("", field, text, "expected bcc, fcc, hcp or hex2d");
}

const char* latticeName(LatticeType type) {
    switch (type) {
        case LatticeType::Bcc:
            return "bcc";
        case LatticeType::Fcc:
            return "fcc";
        case LatticeType::Hcp:
            return "hcp";
        case LatticeType::Hex2d:
            return "hex2d";
    }
    return "";
}

Covering coverVolume(const Volume& volume, const CoveringSpec& spec) {
    if (!(spec.max_dist > 0) || !std::isfinite(spec.max_dist)) {
        throw Error("", "max_dist", std::to_string(spec.max_dist), "expected a positive length");
    }
    if (spec.k < 1 || spec.k > kMaxCoverage) {
        throw Error("", "k", std::to_string(spec.k),
                    "expected 1 to " + std::to_string(kMaxCoverage) + " cameras");
    }
    Covering covering = spec.lattice == LatticeType::Hex2d ? coverWithLayers(volume, spec)
                                                           : coverWithLattice(volume, spec);
    sortPoints(covering.points);
    return covering;
}

}  // namespace odibr
