#pragma once
// How much of what a virtual camera could look at a rig lets it see through disk windows
// (dissertation §4.7): from a position, the fraction of ray directions whose line crosses the
// disk of at least one camera that sees in that direction. Directions that no camera of the
// rig sees at all are left out, since no radius can help them.

#include <cstddef>
#include <vector>

#include "odibr/camera.h"
#include "odibr/disk_window.h"
#include "odibr/lattice.h"

namespace odibr {

// n directions spread evenly over the unit sphere (a Fibonacci spiral).
[[nodiscard]] std::vector<Vec3d> sphereDirections(int n);

class CoverageProbe {
  public:
    CoverageProbe(std::vector<Camera> cameras, DiskWindow window, int directions);
    // Fraction of the seen directions covered from a position (1 when none is seen).
    [[nodiscard]] double coveredFraction(const Vec3d& position) const;
    // Fraction of all directions that some camera sees.
    [[nodiscard]] double seenFraction() const;

  private:
    std::vector<Camera> m_cameras;
    DiskWindow m_window;
    std::vector<Vec3d> m_directions;         // the seen ones
    std::vector<std::vector<int>> m_seeing;  // per direction, the cameras that see it
    std::size_t m_all_directions;
};

struct CoverageReport {
    std::vector<Vec3d> positions;
    std::vector<double> fractions;  // per position
    double mean = 0, min = 1;
    std::size_t full = 0;  // positions with every seen direction covered
    double seen = 0;       // fraction of directions some camera sees
    // Around `centre`: the largest sphere radius / cube half edge with every sampled position
    // fully covered (to within `step`; 0 when the centre itself is not).
    double sphere_radius = 0, cube_half_edge = 0, step = 0;
    // Whether the search reached its limit (the volume's farthest corner) still covered: the
    // size is then a lower bound.
    bool sphere_at_limit = false, cube_at_limit = false;
};

// `samples` positions of the volume (a low-discrepancy sequence, so runs repeat exactly) and
// the full-coverage sphere and cube around `centre`, searched out to the volume's extent.
[[nodiscard]] CoverageReport measureCoverage(const CoverageProbe& probe, const Volume& volume,
                                             const Vec3d& centre, int samples);

}  // namespace odibr
