// Icosphere rig: the icosahedron's vertices, each triangle split in four per further level
// with the new vertices pushed onto the sphere (Blender's icosphere).

#include <array>
#include <cmath>
#include <map>
#include <utility>

#include "odibr/rig.h"

namespace odibr {
namespace {

using Triangle = std::array<int, 3>;

Vec3d onSphere(double azimuth_deg, double z) {
    const double r = std::sqrt(1 - z * z);
    return {r * std::cos(radians(azimuth_deg)), r * std::sin(radians(azimuth_deg)), z};
}

// Poles on ±Z and a vertex at azimuth 0 of the upper ring. Order: south pole, lower ring
// (azimuth −36° − 72°k), upper ring (−72° − 72°k), north pole.
void icosahedron(std::vector<Vec3d>& vertices, std::vector<Triangle>& triangles) {
    const double z = 1 / std::sqrt(5.0);  // height of the two rings on the unit sphere
    vertices.push_back(-Vec3d::UnitZ());
    for (int k = 0; k < 5; ++k) vertices.push_back(onSphere(-36.0 - 72.0 * k, -z));
    for (int k = 0; k < 5; ++k) vertices.push_back(onSphere(-72.0 - 72.0 * k, z));
    vertices.push_back(Vec3d::UnitZ());
    for (int k = 0; k < 5; ++k) {
        const int lower = 1 + k, lower_next = 1 + (k + 1) % 5;
        const int upper = 6 + k, upper_next = 6 + (k + 1) % 5;
        triangles.push_back({0, lower, lower_next});
        triangles.push_back({lower, lower_next, upper});
        triangles.push_back({upper, upper_next, lower_next});
        triangles.push_back({11, upper, upper_next});
    }
}

void subdivide(std::vector<Vec3d>& vertices, std::vector<Triangle>& triangles) {
    std::map<std::pair<int, int>, int> midpoints;  // shared edges get one vertex
    auto midpoint = [&](int a, int b) {
        const auto key = std::minmax(a, b);
        const auto found = midpoints.find(key);
        if (found != midpoints.end()) return found->second;
        vertices.push_back((vertices[a] + vertices[b]).normalized());
        return midpoints[key] = int(vertices.size()) - 1;
    };
    std::vector<Triangle> finer;
    for (const Triangle& t : triangles) {
        const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
        finer.push_back({t[0], ab, ca});
        finer.push_back({t[1], bc, ab});
        finer.push_back({t[2], ca, bc});
        finer.push_back({ab, bc, ca});
    }
    triangles = std::move(finer);
}

}  // namespace

std::vector<RigPose> rigPoses(const IcosphereRig& rig) {
    std::vector<Vec3d> vertices;
    std::vector<Triangle> triangles;
    icosahedron(vertices, triangles);
    for (int level = 1; level < rig.subdivisions; ++level) subdivide(vertices, triangles);
    std::vector<RigPose> poses;
    for (const Vec3d& n : vertices) {
        poses.push_back({rig.radius * n, rig.facing == Facing::Outward ? n : Vec3d(-n)});
    }
    return poses;
}

}  // namespace odibr
