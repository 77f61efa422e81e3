#pragma once
// Light fields and their ground truth rendered by Blender's Cycles from a .blend scene.
//
// odibr starts Blender (`blender -b`) with its own script (python/blender/odibr_blender.py),
// which renders every camera of the rig and of the gt views into a multilayer EXR: linear
// colour from all samples under the scene's pixel filter, and the Z pass, which Cycles takes
// from the pixel centre's sample. odibr turns each into the light field's files: colour as 16-bit
// sRGB PNG (Blender's Standard view transform, never Filmic) or linear float EXR, depth as float
// EXR in metres (planar z for perspective cameras, distance for equirectangular ones, as the Z
// pass stores them), and, once every camera is done, the MPEG cameras.json with the observed
// Depth_range.
//
// World axes are Blender's (X, Y, Z with Z up, which odibr reads as MPEG's X forward, Y left,
// Z up), lengths in metres (a scene's units are scaled by its unit scale); a Blender camera looks
// down its −Z with +Y up, where odibr's camera frame looks down +z with y down.
//
// The work is resumable and shardable: each camera's files are written atomically and a camera
// whose files exist is not rendered again, so a killed run resumes where it stopped and the
// shards of a cluster array (shard.h) render disjoint parts of the same folder.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "odibr/camera.h"
#include "odibr/shard.h"

namespace odibr {

// A camera as Cycles takes it: the camera object's world matrix and its lens (sensor fit
// horizontal, shift in units of the image width) or equirectangular panorama (longitude
// positive to the right, unlike MPEG's).
struct BlenderCamera {
    bool panorama = false;
    int width = 0, height = 0;
    Eigen::Matrix4d matrix_world = Eigen::Matrix4d::Identity();
    double sensor_width_mm = 36, lens_mm = 0, shift_x = 0, shift_y = 0;
    double longitude_min = 0, longitude_max = 0, latitude_min = 0, latitude_max = 0;  // radians
};
// Refuses (odibr::Error) what a Blender camera cannot be: lens distortion, fx != fy.
[[nodiscard]] BlenderCamera blenderCameraOf(const Camera& camera);
// The same as the JSON object that odibr_blender.py's apply_camera() puts on a Blender camera.
[[nodiscard]] std::string blenderCameraJson(const Camera& camera);

enum class CaptureColor { Png16, Exr };

struct BlenderCaptureOptions {
    std::filesystem::path scene;  // the .blend file
    std::filesystem::path out;    // the light field's folder; gt views in out/gt
    std::vector<Camera> rig, gt;
    int samples = 64;  // Cycles samples per pixel (no denoising: Debian's Blender has none)
    int seed = 0;
    int threads = 0;      // Blender's render threads, 0 = all cores
    int frame_start = 1;  // the Blender frame of the light field's first frame
    int frames = 1;       // more than 1: a video light field (image sequences)
    CaptureColor color = CaptureColor::Png16;
    // Depth of the world background: 0 marks it invalid; D > 0 puts it on a sphere of radius D
    // metres around each camera.
    double background_depth = 0;
    Shard shard;
    std::string blender = "blender";  // the program, a path or a name looked up on PATH
    std::filesystem::path script;     // Blender's side; empty: installedBlenderScript()
};

// One camera and frame finished by this run.
struct CaptureProgress {
    std::string camera;  // "gt/NAME" for a gt view
    std::size_t frame = 0;
    std::size_t done = 0, total = 0;  // of this run's share, counting this one
    double seconds = 0;               // Blender's time for it
    double eta_seconds = 0;           // for the rest of the share, from the mean so far
};

struct BlenderCaptureStats {
    std::size_t items = 0;       // cameras × frames in this share
    std::size_t skipped = 0;     // found finished
    std::size_t rendered = 0;    // by this run
    double blender_seconds = 0;  // Blender's own time for the rendered items
    double seconds = 0;          // wall time of the run
    std::string blender_version;
    // Every item of every share is finished and cameras.json is written.
    bool complete = false;
    double depth_near = 0, depth_far = 0;  // observed over the rig, once complete
};

// Renders what the shard still lacks. Throws odibr::Error for a Blender that cannot be run, a
// scene it cannot open or without geometry, and a folder that holds a capture with other
// settings; Interrupted on SIGINT/SIGTERM (Blender is stopped, no file is left half-written).
BlenderCaptureStats captureWithBlender(
    const BlenderCaptureOptions& options,
    const std::function<void(const CaptureProgress&)>& progress = {});

// Blender's side as installed beside the library (share/odibr/blender/odibr_blender.py), else
// the source tree's.
[[nodiscard]] std::filesystem::path installedBlenderScript();

}  // namespace odibr
