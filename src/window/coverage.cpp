#include "odibr/coverage.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace odibr {

namespace {

constexpr int kShells = 32;          // radii tried for the full-coverage sphere and cube
constexpr int kShellPositions = 48;  // positions per shell

// The radical inverse of i in a prime base: the Halton sequence, for repeatable samples.
double halton(std::size_t i, int base) {
    double f = 1, r = 0;
    for (; i > 0; i /= base) {
        f /= base;
        r += f * double(i % base);
    }
    return r;
}

Vec3d haltonPoint(std::size_t i) {
    return {halton(i + 1, 2), halton(i + 1, 3), halton(i + 1, 5)};
}

// Whether every position of the shell is fully covered.
bool shellCovered(const CoverageProbe& probe, const std::vector<Vec3d>& positions) {
    std::vector<char> covered(positions.size());
    tbb::parallel_for(std::size_t(0), positions.size(), [&](std::size_t i) {
        covered[i] = probe.coveredFraction(positions[i]) >= 1.0;
    });
    return std::all_of(covered.begin(), covered.end(), [](char c) { return c != 0; });
}

// Largest shell size s (a multiple of `step`) such that every shell up to s is covered;
// `at_limit` when the last shell searched was covered too (s is then only a lower bound).
template <typename ShellAt>
double largestCovered(const CoverageProbe& probe, double step, bool& at_limit, ShellAt&& shell_at) {
    at_limit = false;
    if (!shellCovered(probe, shell_at(0.0))) return 0;
    for (int j = 1; j <= kShells; ++j) {
        if (!shellCovered(probe, shell_at(j * step))) return (j - 1) * step;
    }
    at_limit = true;
    return kShells * step;
}

}  // namespace

std::vector<Vec3d> sphereDirections(int n) {
    std::vector<Vec3d> directions;
    const double golden = kPi * (3 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
        const double z = 1 - (2 * i + 1.0) / n, r = std::sqrt(std::max(0.0, 1 - z * z));
        directions.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
    }
    return directions;
}

CoverageProbe::CoverageProbe(std::vector<Camera> cameras, DiskWindow window, int directions)
    : m_cameras(std::move(cameras)), m_window(window), m_all_directions(std::size_t(directions)) {
    for (const Vec3d& d : sphereDirections(directions)) {
        std::vector<int> seeing;
        for (int i = 0; i < int(m_cameras.size()); ++i) {
            if (m_cameras[i].seesDirection(d)) seeing.push_back(i);
        }
        if (seeing.empty()) continue;
        m_directions.push_back(d);
        m_seeing.push_back(std::move(seeing));
    }
}

double CoverageProbe::seenFraction() const {
    return m_all_directions ? double(m_directions.size()) / double(m_all_directions) : 0.0;
}

double CoverageProbe::coveredFraction(const Vec3d& position) const {
    if (m_directions.empty()) return 1.0;
    std::size_t covered = 0;
    for (std::size_t k = 0; k < m_directions.size(); ++k) {
        const Vec3d& d = m_directions[k];
        for (const int i : m_seeing[k]) {
            const Camera& c = m_cameras[i];
            if (m_window.weight(position, d, c.C, c.windowAxis()) > 0) {
                ++covered;
                break;
            }
        }
    }
    return double(covered) / double(m_directions.size());
}

CoverageReport measureCoverage(const CoverageProbe& probe, const Volume& volume,
                               const Vec3d& centre, int samples) {
    CoverageReport report;
    report.seen = probe.seenFraction();
    for (int i = 0; i < samples; ++i) report.positions.push_back(volume.pointAt(haltonPoint(i)));
    report.fractions.resize(report.positions.size());
    tbb::parallel_for(std::size_t(0), report.positions.size(), [&](std::size_t i) {
        report.fractions[i] = probe.coveredFraction(report.positions[i]);
    });
    double sum = 0;
    for (const double f : report.fractions) {
        sum += f;
        report.min = std::min(report.min, f);
        report.full += f >= 1.0;
    }
    report.mean = samples > 0 ? sum / samples : 0;

    // Out to the farthest corner of the volume's bounding box, seen from the centre.
    const Vec3d h = volume.halfExtent();
    double extent = 0;
    for (int c = 0; c < 8; ++c) {
        const Vec3d corner =
            volume.centre +
            Vec3d((c & 1) ? h.x() : -h.x(), (c & 2) ? h.y() : -h.y(), (c & 4) ? h.z() : -h.z());
        extent = std::max(extent, (corner - centre).norm());
    }
    report.step = extent / kShells;
    const std::vector<Vec3d> unit = sphereDirections(kShellPositions);
    report.sphere_radius =
        largestCovered(probe, report.step, report.sphere_at_limit, [&](double r) {
            std::vector<Vec3d> shell;
            for (const Vec3d& d : unit) shell.push_back(centre + r * d);
            return shell;
        });
    report.cube_half_edge = largestCovered(probe, report.step, report.cube_at_limit, [&](double s) {
        Volume cube;
        cube.extent = Vec3d::Constant(2 * s);
        cube.centre = centre;
        std::vector<Vec3d> shell;
        for (int i = 0; i < kShellPositions; ++i)
            shell.push_back(cube.surfacePointAt(haltonPoint(i)));
        // The corners are the hardest points of a cube shell.
        for (int c = 0; c < 8; ++c) {
            shell.push_back(centre +
                            s * Vec3d((c & 1) ? 1 : -1, (c & 2) ? 1 : -1, (c & 4) ? 1 : -1));
        }
        return shell;
    });
    return report;
}

}  // namespace odibr
