#pragma once
// The offline extension of a light field (dissertation chapter 5): extension cameras packed
// through a viewing volume, each rendered with the ray renderer, written as a light field
// that odibr (and MPEG tools) read back.
//
// Output folder DIR:
//   <name>.png, <name>_depth.exr, <name>_holes.png   one rendered view (see film.h)
//   extend-job.json        what the job renders: settings and the planned cameras
//   extend-done.json       views finished by an unsharded run (or the MPI job's rank 0)
//   extend-done-shard-I-of-N.json                    views finished by shard I of N
//   cameras.json           the extended light field, written once every view is done
// Every file appears complete or not at all, so a killed run loses at most the views it was
// rendering; a rerun of the same command skips the finished ones.
//
// Camera names: e0000, e0001, ... (at least four digits) in the covering's order. A cubemap
// extension camera is six 90° perspective faces named <name>_px, _nx, _py, _ny, _pz, _nz,
// looking along the world +X (front), −X (back), +Y (left), −Y (right), +Z (up) and −Z (down)
// (cube_faces.h).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "odibr/camera_json.h"
#include "odibr/lattice.h"
#include "odibr/render.h"
#include "odibr/shard.h"

namespace odibr {

enum class ExtensionProjection { Erp, Cubemap, Perspective };

// "erp" | "cubemap" | "perspective".
[[nodiscard]] ExtensionProjection parseExtensionProjection(
    const std::string& text, const std::string& field = "--projection");
[[nodiscard]] const char* extensionProjectionName(ExtensionProjection projection);

struct ExtensionCameraSettings {
    ExtensionProjection projection = ExtensionProjection::Erp;
    int width = 2048, height = 1024;  // the image; for a cubemap, each face
    double fov_deg = 90;              // perspective only: horizontal field of view
    double depth_near = 0.1, depth_far = 100;
};

// "WxH" or "N" (erp: N × N/2; cubemap and perspective: N × N); a cubemap face is square.
void parseExtensionResolution(const std::string& text, ExtensionCameraSettings& settings,
                              const std::string& field = "--res");

// The cameras of the extension: one per point, or six faces per point for a cubemap, each with
// its colour and depth file names set.
[[nodiscard]] std::vector<CameraEntry> extensionCameras(const std::vector<Vec3d>& points,
                                                        const ExtensionCameraSettings& settings);
[[nodiscard]] int camerasPerPoint(ExtensionProjection projection);
// Uncompressed bytes of the extended light field: 8-bit RGB colour and float depth per pixel.
[[nodiscard]] std::uint64_t estimatedStorageBytes(std::size_t points,
                                                  const ExtensionCameraSettings& settings);
// "28.3 GB"
[[nodiscard]] std::string storageText(std::uint64_t bytes);

// What a job will do, once planned and checked against DIR.
struct ExtendPlan {
    std::size_t points = 0, cameras = 0;  // extension cameras (cubemap: faces) of the job
    std::size_t assigned = 0, skipped = 0;
    ShardRange range;
    std::string arrangement;
    double spacing = 0;
    RadiusChoice radius;
    bool radius_auto = true;
    Vec3d centre = Vec3d::Zero();
    std::uint64_t storage_bytes = 0;
};

struct ExtendOptions {
    std::filesystem::path light_field;
    std::filesystem::path out;
    Volume volume;
    bool centre_given = false;  // else the volume is centred on the input rig's centre
    CoveringSpec covering;
    ExtensionCameraSettings cameras;
    bool depth_range_given = false;  // else the inputs' widest declared depth range
    RenderOptions render;            // method ray; blend.window.radius 0 = auto
    Shard shard;
    bool quiet = false;                              // no progress line
    std::function<void(const ExtendPlan&)> on_plan;  // called before the first view renders
};

struct ExtendSummary {
    std::size_t cameras = 0;   // in the whole job
    std::size_t assigned = 0;  // in this process's share
    std::size_t skipped = 0;   // already finished
    std::size_t rendered = 0;  // by this process (all ranks under MPI)
    double seconds = 0;
    bool complete = false;              // every view of the job is done and cameras.json written
    bool report = true;                 // this process speaks for the job (rank 0 under MPI)
    std::vector<std::size_t> per_rank;  // views each MPI rank rendered (empty without MPI)
};

// Plans the job, checks DIR against an earlier run of it, renders the views of this process's
// share that are not finished yet and writes cameras.json when the whole job is done. Under
// MPI (when built with it and started by mpirun), the ranks share the views dynamically and
// rank 0 records them. Bad input or a DIR of a different job: odibr::Error, before any view
// is rendered.
ExtendSummary runExtension(const ExtendOptions& options);

// Writes DIR/cameras.json when every view of the job in DIR is finished; otherwise throws
// odibr::Error naming the number of views missing and the first of them.
std::size_t mergeExtension(const std::filesystem::path& dir);

// Whether this build shares views across MPI ranks.
[[nodiscard]] bool mpiAvailable();

}  // namespace odibr
