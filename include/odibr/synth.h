#pragma once
// A small exact truth source: procedural scenes of quads, boxes, spheres and cylinders with
// analytic ray intersection, solid procedural textures, Lambertian shading under one fixed
// directional light (no shadows, no global illumination) and perfect planar mirrors.
//
// Colour is anti-aliased by stratified supersampling (S×S jittered samples per pixel, box
// filter) in linear light; depth is exact at pixel centres (one ray through (col+0.5,
// row+0.5)): planar z for perspective cameras, distance for equirectangular ones, 0 where the
// ray hits nothing. A mirror pixel's depth is the mirror surface's; its colour is what the
// mirror reflects.

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "odibr/camera.h"
#include "odibr/image.h"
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

    struct Hit {
        double t;
        Vec3d normal;  // unit, facing the ray's origin
        const SynthObject* object;
    };
    // The nearest object along origin + t·dir (dir unit), ignoring `skip`.
    [[nodiscard]] std::optional<Hit> intersect(const Vec3d& origin, const Vec3d& dir,
                                               const SynthObject* skip = nullptr) const;
    // Linear RGB in [0, 1] seen along the ray; black where it leaves the scene.
    [[nodiscard]] Vec3d radiance(const Vec3d& origin, const Vec3d& dir) const;
};

// Built-in scenes, all around the origin (where rigs are centred):
//   plane   one smoothly textured 16 × 16 m plane 2 m ahead (x = 2), nothing else
//   room    a closed 9 × 7 × 3 m room (walls 3.5–5 m away, floor 1.5 m below) with checker,
//           stripe and noise textures at several frequencies and boxes, spheres and
//           cylinders 0.8–4 m from the centre
//   mirror  the room with a 1.6 × 1.8 m perfect mirror 3 m ahead, turned 20° about Z
//   deep    small spheres 0.5 m from the centre (0.1 m from a 0.4 m rig), objects at 2, 10,
//           50 and 200 m and a sky sphere at 1000 m
[[nodiscard]] std::vector<std::string> sceneNames();
[[nodiscard]] SynthScene makeScene(const std::string& name);  // odibr::Error on unknown names

// Renders colour (linear RGB, 3 channels) and depth (1 channel) of one view; samples ≥ 1 per
// axis (1 traces the pixel centre only). TBB-parallel over rows; deterministic.
void renderView(const SynthScene& scene, const Camera& camera, int samples, Image& color,
                Image& depth);

// Ground-truth view sets, built with `settings` around the rig centre:
//   the four directions at the centre: A_front (+X), A_left (+Y), A_back, A_right;
//   ring views: 4 per ring (azimuths 45°, 135°, 225°, 315°) on horizontal rings at 0.25, 0.5
//   and 0.75 of the rig radius, all looking front (+X), named ring25_az045 and so on.
[[nodiscard]] std::vector<Camera> centreViews(const Vec3d& centre, const CameraSettings& settings);
[[nodiscard]] std::vector<Camera> ringViews(const Vec3d& centre, double rig_radius,
                                            const CameraSettings& settings);
// GT spec: "default" (= "centre+rings"), "centre", "rings", "none", a cameras.json file
// (cameras as they are), or a rig spec (cameras named gt000...); several joined by '+'.
// The rig radius is the largest distance of a rig camera from the rig's mean centre.
[[nodiscard]] std::vector<Camera> gtViews(const std::string& spec, const std::vector<Camera>& rig,
                                          const CameraSettings& settings);

struct SynthStats {
    std::size_t views = 0;
    double seconds = 0;
    double depth_near = 0, depth_far = 0;  // the range the views' depth actually spans
};
// Renders every camera into DIR as a light field: <name>_color.png (8-bit sRGB),
// <name>_depth.exr (float metres) and, last, cameras.json with NameColor/NameDepth and
// Depth_range set to the true range of the rendered depth. Throws odibr::Error when no
// camera sees the scene.
SynthStats writeSyntheticViews(const SynthScene& scene, const std::vector<Camera>& cameras,
                               int samples, const std::filesystem::path& dir,
                               const std::string& content_name);
// The rig's light field in DIR and the gt views' in DIR/gt (skipped when gt is empty).
struct SynthLightFieldStats {
    SynthStats rig, gt;
};
SynthLightFieldStats writeSyntheticLightField(const SynthScene& scene,
                                              const std::vector<Camera>& rig,
                                              const std::vector<Camera>& gt, int samples,
                                              const std::filesystem::path& dir);

}  // namespace odibr
