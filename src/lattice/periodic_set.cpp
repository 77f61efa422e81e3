#include "periodic_set.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace odibr {

namespace {

// Heights of the fundamental cell: the distance between each pair of opposite faces (sides).
double smallestHeight(const PeriodicSet& set) {
    const Mat3d& b = set.basis;
    if (set.dims == 2) {
        const double area = b.col(0).cross(b.col(1)).norm();
        return std::min(area / b.col(0).norm(), area / b.col(1).norm());
    }
    const double volume = std::abs(b.determinant());
    double h = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
        h = std::min(h, volume / b.col((i + 1) % 3).cross(b.col((i + 2) % 3)).norm());
    }
    return h;
}

// Lattice coordinates of a point (of the set's plane, for planar sets).
Vec3d latticeCoordinates(const PeriodicSet& set, const Vec3d& p) {
    if (set.dims == 3) return set.basis.inverse() * p;
    Eigen::Matrix<double, 3, 2> b = set.basis.leftCols<2>();
    const Eigen::Vector2d u = b.colPivHouseholderQr().solve(p);
    return {u.x(), u.y(), 0};
}

// The set's points whose cell index n has |n_i| ≤ reach, motif offsets reduced into the
// fundamental cell first: every point within reach · smallestHeight of the cell is among them.
std::vector<Vec3d> pointsAround(const PeriodicSet& set, int reach) {
    std::vector<Vec3d> reduced;
    for (const Vec3d& o : set.motif) {
        Vec3d u = latticeCoordinates(set, o);
        for (int i = 0; i < set.dims; ++i) u[i] -= std::floor(u[i]);
        reduced.push_back(set.basis * u);
    }
    std::vector<Vec3d> points;
    const int rz = set.dims == 3 ? reach : 0;
    for (int a = -reach; a <= reach; ++a) {
        for (int b = -reach; b <= reach; ++b) {
            for (int c = -rz; c <= rz; ++c) {
                const Vec3d cell = set.basis * Vec3d(a, b, c);
                for (const Vec3d& o : reduced) points.push_back(cell + o);
            }
        }
    }
    return points;
}

struct Cell {
    double upper;  // bound on the k-th distance anywhere in the cell
    Vec3d lo;      // lattice coordinates of the corner
    double size;   // edge in lattice coordinates
    bool operator<(const Cell& other) const { return upper < other.upper; }
};

}  // namespace

double PeriodicSet::cellMeasure() const {
    const double cell =
        dims == 3 ? std::abs(basis.determinant()) : basis.col(0).cross(basis.col(1)).norm();
    return cell / double(motif.size());
}

double PeriodicSet::nearestNeighbourDistance() const {
    const std::vector<Vec3d> points = pointsAround(*this, 2);
    double best = std::numeric_limits<double>::infinity();
    for (const Vec3d& o : motif) {
        for (const Vec3d& p : points) {
            const double d = (p - o).norm();
            if (d > 1e-12) best = std::min(best, d);
        }
    }
    return best;
}

PeriodicSet unitSet(LatticeType type) {
    PeriodicSet set;
    const double r3 = std::sqrt(3.0);
    switch (type) {
        case LatticeType::Bcc:
            set.motif = {Vec3d::Zero(), Vec3d::Constant(0.5)};
            break;
        case LatticeType::Fcc:
            set.motif = {Vec3d::Zero(), Vec3d(0, 0.5, 0.5), Vec3d(0.5, 0, 0.5), Vec3d(0.5, 0.5, 0)};
            break;
        case LatticeType::Hcp: {
            const double layer = std::sqrt(2.0 / 3.0);  // between close-packed layers
            set.basis.col(0) = Vec3d(1, 0, 0);
            set.basis.col(1) = Vec3d(0.5, r3 / 2, 0);
            set.basis.col(2) = Vec3d(0, 0, 2 * layer);
            set.motif = {Vec3d::Zero(), Vec3d(0.5, r3 / 6, layer)};
            break;
        }
        case LatticeType::Hex2d:
            set.basis.col(0) = Vec3d(1, 0, 0);
            set.basis.col(1) = Vec3d(0.5, r3 / 2, 0);
            set.basis.col(2) = Vec3d::Zero();
            set.dims = 2;
            break;
    }
    return set;
}

PeriodicSet unionOfShifted(const PeriodicSet& set, int copies, const Vec3d& shift) {
    PeriodicSet out = set;
    out.motif.clear();
    for (int j = 0; j < copies; ++j) {
        for (const Vec3d& o : set.motif) out.motif.push_back(o + double(j) * shift);
    }
    return out;
}

double coveringRadius(const PeriodicSet& set, int k, double tolerance) {
    // Relative to the nearest-neighbour distance.
    const int dims = set.dims;
    const double unit = set.nearestNeighbourDistance();
    const double height = smallestHeight(set);
    double upper = std::numeric_limits<double>::infinity();
    // The bound holds whatever points are enumerated (fewer points only lengthen the k-th
    // distance); a wider enumeration is tried until it holds every point within the bound.
    for (int reach = 2; reach <= 8; ++reach) {
        std::vector<Vec3d> points = pointsAround(set, reach);
        if (int(points.size()) < k) continue;
        std::vector<double> squared(points.size());
        const auto kth = [&](const Vec3d& x) {
            for (std::size_t i = 0; i < points.size(); ++i)
                squared[i] = (points[i] - x).squaredNorm();
            std::nth_element(squared.begin(), squared.begin() + (k - 1), squared.end());
            return std::sqrt(squared[k - 1]);
        };
        // The largest distance from a sub-cell's centre to its corners (lattice coordinates).
        const auto circumradius = [&](double size) {
            double r = 0;
            for (int c = 0; c < (1 << dims); ++c) {
                Vec3d u = Vec3d::Zero();
                for (int i = 0; i < dims; ++i) u[i] = (c >> i & 1) ? size / 2 : -size / 2;
                r = std::max(r, (set.basis * u).norm());
            }
            return r;
        };
        // Only points within a first bound of the cell can be anyone's k nearest there.
        Vec3d middle = Vec3d::Zero();
        for (int i = 0; i < dims; ++i) middle[i] = 0.5;
        const Vec3d cell_centre = set.basis * middle;
        const double first_bound = kth(cell_centre) + circumradius(1.0);
        const double reach_limit = first_bound + circumradius(1.0);
        points.erase(
            std::remove_if(points.begin(), points.end(),
                           [&](const Vec3d& p) { return (p - cell_centre).norm() > reach_limit; }),
            points.end());
        squared.resize(points.size());
        double lower = 0;
        std::priority_queue<Cell> queue;
        const auto push = [&](const Vec3d& lo, double size) {
            Vec3d centre = lo;
            for (int i = 0; i < dims; ++i) centre[i] += size / 2;
            const double f = kth(set.basis * centre);
            lower = std::max(lower, f);
            queue.push({f + circumradius(size), lo, size});
        };
        constexpr int kStart = 4;
        for (int a = 0; a < kStart; ++a) {
            for (int b = 0; b < kStart; ++b) {
                for (int c = 0; c < (dims == 3 ? kStart : 1); ++c) {
                    push(Vec3d(a, b, c) / kStart, 1.0 / kStart);
                }
            }
        }
        // Split the cell with the highest bound until the bound meets the best value found.
        while (queue.top().upper > lower + tolerance * unit) {
            const Cell cell = queue.top();
            queue.pop();
            const double half = cell.size / 2;
            for (int c = 0; c < (1 << dims); ++c) {
                Vec3d lo = cell.lo;
                for (int i = 0; i < dims; ++i) lo[i] += (c >> i & 1) ? half : 0;
                push(lo, half);
            }
        }
        upper = std::min(upper, queue.top().upper);
        if (upper <= reach * height) break;
    }
    return upper;
}

}  // namespace odibr
