#pragma once
// Camera rigs (dissertation §3.4): planes, cubes, UV spheres and icospheres of cameras, each
// camera facing outward or inward along the rig's surface normal.
//
// Rig spec grammar (the text form every command accepts, e.g. --rig):
//   spec    := shape {":" option}
//   shape   := "icosphere:" SUBDIV ":" RADIUS
//            | "uvsphere:" RINGS ":" SEGMENTS ":" RADIUS
//            | "plane:" NX ":" NY ":" SPACING
//            | "cube:" N ":" SIZE
//   option  := "out" | "in"                 facing (default out)
//            | "grid" | "hex"               plane pattern (default grid)
//            | "curve=" R                   plane curvature radius in metres (default 0, flat)
//            | "round=" R                   cube edge/corner rounding radius (default 0, sharp)
// Examples: "icosphere:2:0.4", "uvsphere:8:16:0.5:in", "plane:5:3:0.1:hex:curve=2",
// "cube:3:1.0:round=0.2". Lengths are metres; the rig is centred on the origin.
//
//   icosphere  SUBDIV ≥ 1 counts like Blender's: 1 is the icosahedron (12 cameras), each level
//              splits every triangle in four: 42, 162, 642, ... (10·4^(SUBDIV−1) + 2).
//   uvsphere   RINGS ≥ 2 latitude bands: a camera at each pole and RINGS − 1 rings between;
//              a ring at latitude φ holds max(1, round(SEGMENTS·cos φ)) cameras, so cameras
//              thin out towards the poles instead of crowding.
//   plane      NX × NY cameras in the world Y–Z plane looking along +X (MPEG forward); hex
//              offsets every other row by half a spacing and packs rows √3/2 apart. With
//              curve=R the plane bends onto a sphere of radius R, axes along its normals:
//              out bulges towards +X (axes diverge), in hollows (axes meet R ahead).
//              A flat plane looks along +X either way.
//   cube       N × N cameras on each face at cell centres of an edge-SIZE cube, along the
//              face normal. round=R (0 < R ≤ SIZE/2) rounds edges and corners with radius R,
//              adds N cameras along each edge and one at each corner, and turns every camera
//              on a rounded part along its surface normal: 6N² + 12N + 8 cameras.
//
// Orientation (roll) convention: the camera's image up is world +Z projected onto the image
// plane; a camera looking straight up (+Z) has image up −X, straight down +X (the limits of
// pitch ∓90° at yaw 0).

#include <string>
#include <variant>
#include <vector>

#include "odibr/camera.h"

namespace odibr {

enum class Facing { Outward, Inward };
enum class PlanePattern { Grid, Hexagonal };

struct IcosphereRig {
    int subdivisions = 2;
    double radius = 0.4;
    Facing facing = Facing::Outward;
};

struct UvSphereRig {
    int rings = 8;
    int segments = 16;
    double radius = 0.4;
    Facing facing = Facing::Outward;
};

struct PlaneRig {
    int nx = 3, ny = 3;
    double spacing = 0.1;
    PlanePattern pattern = PlanePattern::Grid;
    double curvature_radius = 0;  // 0 = flat
    Facing facing = Facing::Outward;
};

struct CubeRig {
    int n = 2;
    double size = 1.0;
    double rounding = 0;  // 0 = sharp edges, no edge or corner cameras
    Facing facing = Facing::Outward;
};

using RigSpec = std::variant<IcosphereRig, UvSphereRig, PlaneRig, CubeRig>;

// Parses the grammar above; throws odibr::Error naming `field` (e.g. "--rig"), the spec and
// the part at fault.
[[nodiscard]] RigSpec parseRigSpec(const std::string& text, const std::string& field = "rig spec");
// Canonical text of a spec; it parses back to the same rig.
[[nodiscard]] std::string rigSpecText(const RigSpec& spec);

// Where a rig camera sits and which way it looks (unit axis), before any camera model.
struct RigPose {
    Vec3d position;
    Vec3d axis;
};

[[nodiscard]] std::vector<RigPose> rigPoses(const IcosphereRig& rig);
[[nodiscard]] std::vector<RigPose> rigPoses(const UvSphereRig& rig);
[[nodiscard]] std::vector<RigPose> rigPoses(const PlaneRig& rig);
[[nodiscard]] std::vector<RigPose> rigPoses(const CubeRig& rig);
[[nodiscard]] std::vector<RigPose> rigPoses(const RigSpec& spec);

// The camera model every camera of a rig shares.
struct CameraSettings {
    Projection projection = Projection::Perspective;
    int width = 256, height = 256;
    double fov_deg = 90;  // horizontal field of view (perspective only)
    double depth_near = 0.1, depth_far = 100;
};

// "perspective" or "erp" (also "equirectangular").
[[nodiscard]] Projection parseProjection(const std::string& text,
                                         const std::string& field = "projection");
struct Resolution {
    int width = 0, height = 0;
};
// "WxH", or "N": N×N, or N×N/2 for equirectangular cameras.
[[nodiscard]] Resolution parseResolution(const std::string& text, Projection projection,
                                         const std::string& field = "resolution");

// World-from-camera rotation looking along `axis` with the roll convention above.
[[nodiscard]] Mat3d rotationLookingAlong(const Vec3d& axis);
// A centred pinhole (cx = W/2, cy = H/2, square pixels) or a full-sphere equirectangular
// camera at `centre` with rotation R_wc; throws odibr::Error on settings out of range.
[[nodiscard]] Camera makeCamera(const CameraSettings& settings, const std::string& name,
                                const Vec3d& centre, const Mat3d& R_wc);

// The rig's cameras, named PREFIX000, PREFIX001, ... and shifted by `centre`.
[[nodiscard]] std::vector<Camera> makeRig(const RigSpec& spec, const CameraSettings& settings,
                                          const Vec3d& centre = Vec3d::Zero(),
                                          const std::string& prefix = "v");

}  // namespace odibr
