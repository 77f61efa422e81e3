#pragma once
// A light field: cameras with their colour and depth images, loaded from a folder that holds
// an MPEG cameras.json. Colour is linear-light RGB (sRGB files are decoded on load); depth is
// float metres, planar for perspective cameras and distance for equirectangular ones, with 0
// wherever the file's depth is invalid.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "odibr/camera_json.h"
#include "odibr/image.h"

namespace odibr {

struct View {
    CameraEntry entry;
    Image color;  // linear RGB, 3 channels
    Image depth;  // 1 channel, 0 = invalid
    // Optional, 1 channel in [0, 1]: the share of each pixel's colour that is view-dependent
    // (view_dependent.h); the renderers blend it into Film::flag. Empty: none.
    Image flag;
    std::size_t invalid_depth = 0;

    [[nodiscard]] const Camera& camera() const { return entry.camera; }
};

struct LightField {
    std::filesystem::path dir;
    std::string content_name;
    std::vector<View> views;

    [[nodiscard]] std::vector<Camera> cameras() const;
};

// DIR may be a folder holding cameras.json or the path of the JSON file itself.
[[nodiscard]] std::filesystem::path cameraFileOf(const std::filesystem::path& dir_or_file);

// The cameras loadLightField loads: every camera of the light field's cameras.json, or those
// named in `only`, in the file's order; no image is read.
[[nodiscard]] CameraList readLightFieldCameras(const std::filesystem::path& dir_or_file,
                                               const std::vector<std::string>& only = {});

// Loads every camera of the light field, or only those named in `only` (unknown names are an
// error), taking frame `frame` (from 0) of video (.yuv) files. Throws odibr::Error naming file,
// field and value on any bad input.
[[nodiscard]] LightField loadLightField(const std::filesystem::path& dir_or_file,
                                        const std::vector<std::string>& only = {},
                                        std::size_t frame = 0);

// The colour / depth file of a camera: NameColor / NameDepth, else the first that exists of
// <Name>_color.png, <Name>.png (colour) and <Name>_depth.exr, <Name>_depth16.png,
// <Name>_depth.png (depth). A name with a frame pattern (%d or %0Nd, e.g. v00_%04d.png) is an
// image sequence: `frame` fills it in.
[[nodiscard]] std::filesystem::path colorFileOf(const std::filesystem::path& dir,
                                                const CameraEntry& entry, std::size_t frame = 0);
[[nodiscard]] std::filesystem::path depthFileOf(const std::filesystem::path& dir,
                                                const CameraEntry& entry, std::size_t frame = 0);
// Refuses (odibr::Error naming `dir`) a camera name that cannot name files inside a folder: empty,
// with a path separator, "." or "..", or with a '%' (it would read as a frame pattern).
void checkCameraFileName(const std::filesystem::path& dir, const std::string& name);
// A file name with its frame pattern (at most one %d or %0Nd, N <= 9) filled in; names
// without one are returned as they are. Throws odibr::Error on any other % sequence.
[[nodiscard]] std::string frameFileName(const std::string& pattern, std::size_t frame);

// A .yuv file is raw planar video (yuv.h) of the camera's resolution, BitDepthColor /
// BitDepthDepth and ColorSpace / DepthColorSpace; `frame` picks its frame. Other files are still
// images.
[[nodiscard]] Image loadColor(const std::filesystem::path& file, const CameraEntry& entry,
                              std::size_t frame = 0);
// Returns depth with invalid samples set to 0 and counts them.
[[nodiscard]] Image loadDepth(const std::filesystem::path& file, const CameraEntry& entry,
                              std::size_t& invalid_count, std::size_t frame = 0);

// Rig statistics.
[[nodiscard]] Vec3d rigCentre(const std::vector<Camera>& cameras);
// Median over cameras of the distance to the nearest other camera (0 for a single camera).
[[nodiscard]] double medianNeighbourSpacing(const std::vector<Camera>& cameras);

}  // namespace odibr
