#pragma once
// The MPEG immersive-video camera JSON (RVS, TMIV, OpenDIBR): reading and writing.
// Keys read: Version, cameras[] with Name, Position, Rotation, Depth_range, Resolution,
// Projection (Perspective | Equirectangular), Focal, Principle_point, Hor_range, Ver_range,
// BitDepthColor, BitDepthDepth, HasInvalidDepth, NameColor, NameDepth, ColorSpace and
// DepthColorSpace (YUV420 | YUV400, for .yuv files; default YUV420); odibr's own optional keys
// Distortion [k1,k2,p1,p2,k3], DepthQuantization (Inverse | Linear), DepthType (Planar |
// Distance, for perspective EXR depth), YuvMatrix (BT709 | BT601, default BT709) and YuvRange
// (Limited | Full, default Limited) for .yuv colour. Unknown keys are ignored.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "odibr/camera.h"
#include "odibr/depth_codec.h"
#include "odibr/yuv.h"

namespace odibr {

struct CameraEntry {
    Camera camera;
    std::string color_file;  // NameColor, relative to the JSON's folder ("" when absent)
    std::string depth_file;  // NameDepth
    int bit_depth_color = 8;
    int bit_depth_depth = 16;
    bool has_invalid_depth = false;
    DepthQuantization depth_quantization = DepthQuantization::Inverse;
    bool depth_is_distance = false;  // float depth stores ray length instead of planar z
    // How .yuv files of the camera are laid out and converted.
    ChromaFormat color_chroma = ChromaFormat::Yuv420;
    ChromaFormat depth_chroma = ChromaFormat::Yuv420;
    YuvColour yuv;
};

struct CameraList {
    std::string content_name;
    std::vector<CameraEntry> cameras;
    int frames = 1;  // Frames_number
};

// Limits that keep a hostile file from allocating the machine away (a camera's image also has at
// most kMaxImagePixels pixels, see image_io.h).
constexpr int kMaxResolution = 1 << 16;
constexpr std::uintmax_t kMaxCameraFileBytes = std::uintmax_t(256) << 20;

[[nodiscard]] CameraList readCameraList(const std::filesystem::path& file);
// The cameras of entries, in order.
[[nodiscard]] std::vector<Camera> camerasOf(const std::vector<CameraEntry>& entries);
// The entries named in `names` (all of them when `names` is empty), in the entries' order;
// `unknown` receives the first name no entry has, or stays empty.
[[nodiscard]] std::vector<CameraEntry> camerasNamed(std::vector<CameraEntry> entries,
                                                    const std::vector<std::string>& names,
                                                    std::string& unknown);
[[nodiscard]] CameraList parseCameraList(const std::string& text, const std::string& file);
void writeCameraList(const std::filesystem::path& file, const CameraList& list);
[[nodiscard]] std::string cameraListText(const CameraList& list);

}  // namespace odibr
