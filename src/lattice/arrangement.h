#pragma once
// The arrangement that k-covers space (or, for hex2d, the plane) with the fewest points per
// unit measure, among the lattice itself and unions of k copies of it spaced evenly along a
// short lattice vector.

#include <string>

#include "odibr/lattice.h"
#include "periodic_set.h"

namespace odibr {

struct Arrangement {
    PeriodicSet set;    // at unit scale
    double radius = 0;  // its k-covering radius (an upper bound, see coveringRadius)
    std::string name;   // "bcc", "3 x bcc"
    // Points per unit measure when scaled so that radius = 1.
    [[nodiscard]] double density() const {
        const double r = radius;
        return (set.dims == 3 ? r * r * r : r * r) / set.cellMeasure();
    }
};

// Computed once per (lattice, k) and kept for the process.
[[nodiscard]] const Arrangement& bestArrangement(LatticeType type, int k);

}  // namespace odibr
