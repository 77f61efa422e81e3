#include "arrangement.h"

#include <map>
#include <mutex>

namespace odibr {

namespace {

// Short primitive vectors of each unit lattice (no shorter lattice vector points the same way,
// so k evenly spaced copies never coincide).
std::vector<Vec3d> shortVectors(LatticeType type) {
    const double r3 = std::sqrt(3.0), c = 2 * std::sqrt(2.0 / 3.0);
    switch (type) {
        case LatticeType::Bcc:
            return {Vec3d(0.5, 0.5, 0.5), Vec3d(1, 0, 0), Vec3d(1, 1, 0), Vec3d(1.5, 0.5, 0.5)};
        case LatticeType::Fcc:
            return {Vec3d(0.5, 0.5, 0), Vec3d(1, 0, 0), Vec3d(1, 1, 1), Vec3d(1, 0.5, 0.5)};
        case LatticeType::Hcp:
            return {Vec3d(1, 0, 0), Vec3d(1.5, r3 / 2, 0), Vec3d(0, 0, c), Vec3d(1, 0, c)};
        case LatticeType::Hex2d:
            return {Vec3d(1, 0, 0), Vec3d(1.5, r3 / 2, 0), Vec3d(2.5, r3 / 2, 0)};
    }
    return {};
}

// The union that k-covers with the fewest points, found by screening every union of 2 to k
// copies along each short vector (coveringRadius with tolerance 1e-4); copies = 1 is the
// lattice itself. Screening takes minutes for the 3-D lattices, so its outcome is tabled;
// the radius of the choice is still computed, and the lattice alone wins if it is better.
struct Choice {
    int copies;
    int vector;  // index into shortVectors
};
constexpr Choice kBest3d[3][kMaxCoverage] = {
    {{1, 0}, {2, 0}, {3, 1}, {4, 0}, {1, 0}, {1, 0}, {7, 3}, {6, 2}},  // bcc
    {{1, 0}, {2, 0}, {3, 0}, {4, 2}, {4, 2}, {2, 1}, {2, 1}, {6, 3}},  // fcc
    {{1, 0}, {2, 3}, {3, 2}, {3, 2}, {5, 1}, {4, 2}, {5, 2}, {6, 2}},  // hcp
};

constexpr double kScreenTolerance = 1e-4, kFinalTolerance = 1e-6;

Arrangement unionArrangement(LatticeType type, int copies, int vector, int k, double tolerance) {
    const PeriodicSet lattice = unitSet(type);
    if (copies == 1) return {lattice, coveringRadius(lattice, k, tolerance), latticeName(type)};
    const PeriodicSet set =
        unionOfShifted(lattice, copies, shortVectors(type)[vector] / double(copies));
    return {set, coveringRadius(set, k, tolerance),
            std::to_string(copies) + " x " + latticeName(type)};
}

Arrangement compute(LatticeType type, int k) {
    Arrangement best = unionArrangement(type, 1, 0, k, kFinalTolerance);
    if (type != LatticeType::Hex2d) {
        const Choice choice = kBest3d[int(type)][k - 1];
        if (choice.copies > 1) {
            const Arrangement candidate =
                unionArrangement(type, choice.copies, choice.vector, k, kFinalTolerance);
            if (candidate.density() < best.density()) best = candidate;
        }
        return best;
    }
    // The planar search is quick enough to run.
    for (int copies = 2; copies <= k; ++copies) {
        for (int vector = 0; vector < int(shortVectors(type).size()); ++vector) {
            const Arrangement candidate =
                unionArrangement(type, copies, vector, k, kScreenTolerance);
            if (candidate.density() < best.density() * (1 - 1e-9)) best = candidate;
        }
    }
    best.radius = std::min(best.radius, coveringRadius(best.set, k, kFinalTolerance));
    return best;
}

}  // namespace

const Arrangement& bestArrangement(LatticeType type, int k) {
    static std::mutex mutex;
    static std::map<std::pair<int, int>, Arrangement> cache;
    const std::lock_guard<std::mutex> lock(mutex);
    const auto key = std::make_pair(int(type), k);
    auto it = cache.find(key);
    if (it == cache.end()) it = cache.emplace(key, compute(type, k)).first;
    return it->second;
}

}  // namespace odibr
