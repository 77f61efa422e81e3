#pragma once
// The real-time player's step, simulated offline: for each pose of a trace, render the view
// from the k extension cameras nearest to it and nothing else. A k-d tree picks them, so a
// frame costs the same whatever the number of extension cameras; the views of the chosen
// cameras are loaded on demand and kept while the viewer stays among them.
//
// Equirectangular extension views are turned into six cube faces when loaded: a disk window
// only passes rays on the side of a camera's plane it looks towards, so a 360° view serves the
// whole sphere only as faces. Cubemap extensions are used as they are.

#include <filesystem>
#include <istream>
#include <memory>
#include <string>
#include <vector>

#include "odibr/camera_convert.h"
#include "odibr/lightfield.h"
#include "odibr/renderer.h"

namespace odibr {

struct Pose {
    Vec3d position;
    YawPitchRoll angles;
};

// An MPEG pose trace: one "X,Y,Z,Yaw,Pitch,Roll" line per frame (metres, degrees), an optional
// header line; throws odibr::Error naming the file, line and value at fault.
[[nodiscard]] std::vector<Pose> readPoseTrace(const std::filesystem::path& file);
// The same from a stream; `file` names it in errors.
[[nodiscard]] std::vector<Pose> readPoseTrace(std::istream& in, const std::string& file);

// The camera `model` moved to a pose.
[[nodiscard]] Camera cameraAtPose(const Camera& model, const Pose& pose, const std::string& name);
// The camera moved by a pose, as RVS applies a trace to its views: position and yaw, pitch and
// roll each added to the camera's own.
[[nodiscard]] Camera cameraMovedBy(const Camera& camera, const Pose& pose);

// Six 90° faces of an equirectangular view, each width/4 pixels square: colour interpolated
// bilinearly, depth taken from the nearest pixel (never mixed across an edge) and made planar.
[[nodiscard]] std::vector<View> cubeFacesOf(const View& equirectangular);

struct PlaySettings {
    int k = 3;
    BlendSettings blend;        // window.radius 0 = base radius of the extension's spacing
    bool forward_warp = false;  // else the ray renderer
};

struct FrameStats {
    std::vector<std::string> cameras;  // the extension cameras used
    bool reused = false;               // same cameras as the frame before: nothing loaded
    double load_seconds = 0;           // reading (and converting) views, building the renderer
    double render_seconds = 0;
};

class Player {
  public:
    Player(const std::filesystem::path& extended_light_field, PlaySettings settings);
    ~Player();
    Player(const Player&) = delete;
    Player& operator=(const Player&) = delete;

    [[nodiscard]] Film render(const Camera& view, FrameStats* stats = nullptr);
    [[nodiscard]] std::size_t extensionCameras() const;
    [[nodiscard]] double radius() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

}  // namespace odibr
