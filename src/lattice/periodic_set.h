#pragma once
// Periodic point sets (a lattice and a motif of offsets repeated on it) and their k-covering
// radius: the largest distance from a point of space (or, for a planar set, of its plane) to
// its k-th nearest point of the set.

#include <vector>

#include "odibr/geometry.h"
#include "odibr/lattice.h"

namespace odibr {

struct PeriodicSet {
    Mat3d basis = Mat3d::Identity();  // columns; a planar set has dims = 2 and a zero third column
    std::vector<Vec3d> motif{Vec3d::Zero()};
    int dims = 3;

    // Cubic metres (square metres for planar sets) per point.
    [[nodiscard]] double cellMeasure() const;
    [[nodiscard]] double nearestNeighbourDistance() const;
};

// The unit arrangements: bcc and fcc with a cubic cell of edge 1, hcp with nearest-neighbour
// distance 1 and close-packed layers in the XY plane, hex2d the planar hexagonal lattice with
// nearest-neighbour distance 1 in the XY plane.
[[nodiscard]] PeriodicSet unitSet(LatticeType type);

// The union of `copies` copies of `set`, copy j shifted by j · shift.
[[nodiscard]] PeriodicSet unionOfShifted(const PeriodicSet& set, int copies, const Vec3d& shift);

// An upper bound on the k-covering radius, within `tolerance` of the true value: a
// branch-and-bound over the fundamental cell that uses the fact that the distance to the k-th
// nearest point changes no faster than the query point moves.
[[nodiscard]] double coveringRadius(const PeriodicSet& set, int k, double tolerance = 1e-7);

}  // namespace odibr
