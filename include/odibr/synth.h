#pragma once
// A small exact truth source: procedural scenes of quads, boxes, spheres and cylinders with
// analytic ray intersection, solid procedural textures, Lambertian shading under one fixed
// directional light (no shadows, no global illumination) and perfect planar mirrors.
//
// Colour is anti-aliased by stratified supersampling (S×S jittered samples per pixel, box
// filter) in linear light; depth is exact at pixel centres (one ray through (col+0.5,
// row+0.5)): planar z for perspective cameras, distance for equirectangular ones, 0 where the
// ray hits nothing. A mirror pixel's depth is the mirror surface's; its colour is what the
// mirror reflects. renderMirrorTruth gives, for view-dependent rendering, the depth of the
// reflection itself and which pixels show a mirror.

#include <cstddef>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "odibr/camera.h"
#include "odibr/image.h"
#include "odibr/input_faults.h"
#include "odibr/play.h"
#include "odibr/rig.h"

namespace odibr {

// A solid texture: albedo as a function of the world point, so every primitive is textured
// without a parametrisation and every view sees the same colour at the same point.
struct Texture {
    enum class Pattern { Constant, Checker, Stripes, Noise };
    Pattern pattern = Pattern::Constant;
    Vec3d a = Vec3d::Constant(0.5);  // linear albedos the pattern switches or blends between
    Vec3d b = Vec3d::Constant(0.5);
    double period = 1;              // metres: checker cell, stripe period, noise lattice step
    Vec3d across = Vec3d::UnitX();  // stripes: direction across the stripes (unit)
    int octaves = 1;                // noise: octaves, each half the period of the last
    // The pattern is evaluated at point − origin, so that an object which moves carries its
    // texture along instead of sliding through it.
    Vec3d origin = Vec3d::Zero();
};
[[nodiscard]] Vec3d albedoAt(const Texture& texture, const Vec3d& point);

struct Material {
    Texture texture;
    double mirror = 0;  // reflectance of a perfect mirror; 0 = Lambertian
};

// corner + s·edge_u + t·edge_v for s, t in [0, 1].
struct Quad {
    Vec3d corner, edge_u, edge_v;
};
struct Box {  // axis-aligned; seen from inside too
    Vec3d lo, hi;
};
struct Sphere {  // seen from inside too (a sky)
    Vec3d centre;
    double radius;
};
struct Cylinder {  // axis +Z from the centre of its bottom cap, both caps closed
    Vec3d base;
    double radius, height;
};
using Shape = std::variant<Quad, Box, Sphere, Cylinder>;

struct ShapeHit {
    double t;      // along the ray, > 0
    Vec3d normal;  // unit, geometric (not flipped towards the ray)
};
// Nearest intersection of the ray origin + t·dir (dir unit) with 0 < t < t_max.
[[nodiscard]] std::optional<ShapeHit> intersect(
    const Shape& shape, const Vec3d& origin, const Vec3d& dir,
    double t_max = std::numeric_limits<double>::infinity());

struct SynthObject {
    std::string name;
    Shape shape;
    Material material;  // a mirror must be convex: a reflected ray never meets it again
};

struct SynthScene {
    std::string name;
    std::vector<SynthObject> objects;
    Vec3d light = Vec3d(-0.3, 0.4, 1.0).normalized();  // unit direction towards the light
    double ambient = 0.3;  // shade = albedo · (ambient + (1 − ambient) · max(0, n·light))
    int max_bounces = 4;   // mirror reflections followed before a ray turns black
    // The point of interest that the "facing" gt views look at; scenes without one have none.
    std::optional<Vec3d> focus;

    struct Hit {
        double t;
        Vec3d normal;  // unit, facing the ray's origin
        const SynthObject* object;
    };
    // The nearest object along origin + t·dir (dir unit), ignoring `skip`.
    [[nodiscard]] std::optional<Hit> intersect(const Vec3d& origin, const Vec3d& dir,
                                               const SynthObject* skip = nullptr) const;
    // A ray followed through mirror reflections to the first Lambertian surface.
    struct Path {
        int mirrors = 0;               // reflections on the way
        double length = 0;             // along the whole path, up to the surface
        Vec3d weight = Vec3d::Ones();  // product of the mirrors' reflectances
        Vec3d point, normal;           // on the surface; the normal faces the last segment
        // Null where the ray leaves the scene or meets a mirror after max_bounces reflections.
        const SynthObject* surface = nullptr;
    };
    [[nodiscard]] Path trace(const Vec3d& origin, const Vec3d& dir) const;
    // Linear RGB in [0, 1] seen along the ray; black where it leaves the scene.
    [[nodiscard]] Vec3d radiance(const Vec3d& origin, const Vec3d& dir) const;
};

// Built-in scenes, all around the origin (where rigs are centred):
//   plane   one smoothly textured 16 × 16 m plane 2 m ahead (x = 2), nothing else
//   room    a closed 9 × 7 × 3 m room (walls 3.5–5 m away, floor 1.5 m below) with checker,
//           stripe and noise textures at several frequencies and boxes, spheres and
//           cylinders 0.8–4 m from the centre
//   mirror  the room with a 2.6 × 2.0 m perfect mirror (reflectance 0.9) centred at
//           (3, −0.2, 0), vertical and turned 20° about Z, in a 10 cm noise-textured
//           Lambertian frame (a board 1.5 mm behind it); its focus is the mirror's centre
//   deep    small spheres 0.5 m from the centre (0.1 m from a 0.4 m rig), objects at 2, 10,
//           50 and 200 m and a sky sphere at 1000 m
//   thin    a closed room (walls 4.6–5.5 m away) holding, in each of the four horizontal
//           directions, six floor-to-ceiling rods (cylinders) and one horizontal wire (a box)
//           at 1, 2 and 4 m from the centre, 0.5–3 px wide in a 256 px, 100° view there, each
//           rod of one saturated colour in front of muted checker, stripe and noise walls and
//           two screens (1.6 and 2.6 m away); rods are named "rod <direction> ...". Ambient 1
//           (shade = albedo), so a pixel's colour mixes a rod's and its background's in
//           proportion to the rod's coverage of the pixel
//   moving  the room with a checkered ball of radius 0.4 m that circles 1 m around
//           (2.5, 0, 0.3), ahead of the rig and clear of the room's objects, once every 24
//           frames, and a 0.6 m noise-textured cube that slides to and fro along the floor at
//           x = 4.3 between y −1.5 and 1.0 in the same period; both carry their textures along
// Every scene is a function of the frame (from 0); all but `moving` are the same at every frame.
[[nodiscard]] std::vector<std::string> sceneNames();
// odibr::Error on unknown names.
[[nodiscard]] SynthScene makeScene(const std::string& name, std::size_t frame = 0);

// Renders colour (linear RGB, 3 channels) and depth (1 channel) of one view; samples ≥ 1 per
// axis (1 traces the pixel centre only). TBB-parallel over rows; deterministic.
void renderView(const SynthScene& scene, const Camera& camera, int samples, Image& color,
                Image& depth);

// Per pixel centre of `camera`, what the ray shows, as rendering a reflection needs it:
//   virtual_depth  the depth of the surface the ray ends on, with the path through mirrors
//                  unfolded along the first ray: its whole length (planar depth: times the
//                  ray direction's component along the camera axis; distance for
//                  equirectangular cameras); the ordinary depth where no mirror is on the
//                  way; 0 where the path ends in nothing (leaves the scene, max_bounces);
//   mirror_mask    1 where the ray's first hit is a mirror, else 0.
// One channel each; TBB-parallel over rows; deterministic.
void renderMirrorTruth(const SynthScene& scene, const Camera& camera, Image& virtual_depth,
                       Image& mirror_mask);

// Ground-truth view sets, built with `settings` around the rig centre:
//   the four directions at the centre: A_front (+X), A_left (+Y), A_back, A_right;
//   ring views: 4 per ring (azimuths 45°, 135°, 225°, 315°) on horizontal rings at 0.25, 0.5
//   and 0.75 of the rig radius, all looking front (+X), named ring25_az045 and so on;
//   facing views: 6 perspective views that each look at `focus` with a 60° horizontal field
//   of view, 3:2, at the pixels per degree that `settings` have at the image centre (the
//   size rounded, the field of view adjusted to it): F0_centre at the centre and, 0.6 of the
//   rig radius away from it, F1_left, F2_right, F3_up, F4_down (across the centre view's
//   line of sight, as that view sees them) and F5_forward (towards the focus).
[[nodiscard]] std::vector<Camera> centreViews(const Vec3d& centre, const CameraSettings& settings);
[[nodiscard]] std::vector<Camera> ringViews(const Vec3d& centre, double rig_radius,
                                            const CameraSettings& settings);
[[nodiscard]] std::vector<Camera> facingViews(const Vec3d& centre, double rig_radius,
                                              const Vec3d& focus, const CameraSettings& settings);
// GT spec: "default" (= "centre+rings", and "+facing" when there is a focus), "centre",
// "rings", "facing" (odibr::Error without a focus), "none", a cameras.json file (cameras as
// they are), or a rig spec (cameras named gt000...); several joined by '+'. The rig radius is
// the largest distance of a rig camera from the rig's mean centre.
[[nodiscard]] std::vector<Camera> gtViews(const std::string& spec, const std::vector<Camera>& rig,
                                          const CameraSettings& settings,
                                          const std::optional<Vec3d>& focus = std::nullopt);

struct SynthStats {
    std::size_t views = 0, frames = 1;
    double seconds = 0;
    double depth_near = 0, depth_far = 0;  // the range the views' depth actually spans
};
// Renders every camera into DIR as a light field: <name>_color.png (8-bit sRGB),
// <name>_depth.exr (float metres) and, last, cameras.json with NameColor/NameDepth and
// Depth_range set to the true range of the rendered depth. With truth_layers also
// renderMirrorTruth's <name>_virtual_depth.exr (float metres) and <name>_mirror.png (8-bit,
// 255 = mirror), which cameras.json does not list. Throws odibr::Error when no camera sees
// the scene.
SynthStats writeSyntheticViews(const SynthScene& scene, const std::vector<Camera>& cameras,
                               int samples, const std::filesystem::path& dir,
                               const std::string& content_name, bool truth_layers = false);
// A video light field, `frames` holding the scene at each frame: per camera the image sequences
// <name>_color_%04d.png and <name>_depth_%04d.exr (truth layers <name>_virtual_depth_%04d.exr and
// <name>_mirror_%04d.png), and cameras.json with Frames_number and Depth_range over every frame.
// One scene writes the still light field above. With poses (one per frame at least), frame k
// sees every camera moved by poses[k] (cameraMovedBy), as render --poses moves its views;
// cameras.json keeps them unmoved, as render's does.
SynthStats writeSyntheticViews(const std::vector<SynthScene>& frames,
                               const std::vector<Camera>& cameras, int samples,
                               const std::filesystem::path& dir, const std::string& content_name,
                               bool truth_layers = false, const std::vector<Pose>& poses = {});
// The rig's light field in DIR and the gt views' in DIR/gt (skipped when gt is empty), the
// truth layers with the gt views only.
struct SynthLightFieldStats {
    SynthStats rig, gt;
};
SynthLightFieldStats writeSyntheticLightField(const SynthScene& scene,
                                              const std::vector<Camera>& rig,
                                              const std::vector<Camera>& gt, int samples,
                                              const std::filesystem::path& dir,
                                              bool gt_truth_layers = false);
// The same as videos of `frames` (one scene per frame), rig and gt alike; the gt views follow
// gt_poses when given.
SynthLightFieldStats writeSyntheticLightField(const std::vector<SynthScene>& frames,
                                              const std::vector<Camera>& rig,
                                              const std::vector<Camera>& gt, int samples,
                                              const std::filesystem::path& dir,
                                              bool gt_truth_layers = false,
                                              const std::vector<Pose>& gt_poses = {});

// Puts faults into the inputs of the synthetic light field in DIR (as writeSyntheticViews wrote
// them: 8-bit sRGB colour, float depth; every frame) and records them in DIR/input_faults.json;
// its ground truth stays exact.
void putInputFaults(const std::filesystem::path& dir, const InputFaults& faults);

}  // namespace odibr
