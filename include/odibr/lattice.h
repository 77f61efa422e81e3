#pragma once
// Extension-camera placement (dissertation chapter 5, corrected): viewing volumes and the
// covering lattices that fill them so that every point of the volume lies within max_dist of
// at least k cameras (k-coverage).
//
// Volume spec grammar (the text form every command accepts, e.g. --volume):
//   box:W,H,D     a box with extents W, H, D along the world X, Y, Z axes
//   sphere:R      a ball of radius R
//   cylinder:R,H  a cylinder of radius R and height H with its axis along world Z
// Lengths are metres; the volume is centred on a given point.
//
// Lattices: bcc (body-centred cubic, the thinnest lattice covering of 3-space), fcc
// (face-centred cubic), hcp (hexagonal close packing) and hex2d (layers of the hexagonal
// 2-D lattice, for planar and thin volumes). The spacing follows from the arrangement's
// covering radius, computed for the requested k: the largest distance from any point of
// space to its k-th nearest point of the arrangement. For k > 1 the arrangement is either
// the lattice scaled until k points are always within reach, or a union of shifted copies
// of it, whichever needs fewer cameras per cubic metre.
//
// Boundary: the arrangement's points within max_dist of the volume are kept (every point of
// the volume has its k nearest among them), and those outside are moved onto the volume's
// surface, unless two would land on the same spot. Moving a point onto a convex volume brings
// it closer to every point of the volume, so the guarantee holds up to the surface.

#include <string>
#include <vector>

#include "odibr/geometry.h"

namespace odibr {

enum class LatticeType { Bcc, Fcc, Hcp, Hex2d };

// "bcc" | "fcc" | "hcp" | "hex2d"; throws odibr::Error naming `field`.
[[nodiscard]] LatticeType parseLattice(const std::string& text,
                                       const std::string& field = "--lattice");
[[nodiscard]] const char* latticeName(LatticeType type);

struct Volume {
    enum class Shape { Box, Sphere, Cylinder };
    Shape shape = Shape::Box;
    Vec3d extent = Vec3d::Ones();  // box: full extents along X, Y, Z
    double radius = 0;             // sphere, cylinder
    double height = 0;             // cylinder, along Z
    Vec3d centre = Vec3d::Zero();

    [[nodiscard]] bool contains(const Vec3d& p, double tolerance = 0) const;
    // The nearest point of the volume (p itself when inside).
    [[nodiscard]] Vec3d closestPoint(const Vec3d& p) const;
    [[nodiscard]] double distance(const Vec3d& p) const { return (closestPoint(p) - p).norm(); }
    // Half extents of the bounding box.
    [[nodiscard]] Vec3d halfExtent() const;
    [[nodiscard]] double measure() const;  // cubic metres
    [[nodiscard]] double surfaceArea() const;
    // Maps u in [0, 1)³ to a point of the volume, preserving volume: uniform u gives uniform
    // points.
    [[nodiscard]] Vec3d pointAt(const Vec3d& u) const;
    // Maps u in [0, 1)³ to a point on the surface, preserving area.
    [[nodiscard]] Vec3d surfacePointAt(const Vec3d& u) const;
};

// Parses the grammar above; throws odibr::Error naming `field`, the spec and the part at fault.
[[nodiscard]] Volume parseVolume(const std::string& text, const Vec3d& centre = Vec3d::Zero(),
                                 const std::string& field = "--volume");
// Canonical text of a volume's shape (without its centre); it parses back to the same shape.
[[nodiscard]] std::string volumeSpecText(const Volume& volume);

struct CoveringSpec {
    LatticeType lattice = LatticeType::Bcc;
    double max_dist = 0.05;
    int k = 1;
};
constexpr int kMaxCoverage = 8;

struct Covering {
    std::vector<Vec3d> points;   // in a fixed order: by layer along Z, then Y, then X
    std::string arrangement;     // e.g. "bcc", "2 x bcc", "hex2d, 3 layers along Z"
    double spacing = 0;          // nearest-neighbour distance of the arrangement
    double covering_radius = 0;  // proven bound on the distance to the k-th nearest, ≤ max_dist
    double density = 0;          // points per cubic metre, boundary aside
    std::size_t moved = 0;       // points moved onto the surface from outside
};

// The extension-camera positions for a volume; throws odibr::Error for out-of-range settings
// (max_dist ≤ 0, k outside [1, kMaxCoverage], more than kMaxCoveringPoints points).
[[nodiscard]] Covering coverVolume(const Volume& volume, const CoveringSpec& spec);
constexpr std::size_t kMaxCoveringPoints = std::size_t(1) << 24;

}  // namespace odibr
