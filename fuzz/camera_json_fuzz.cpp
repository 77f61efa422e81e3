// Fuzzes the MPEG camera JSON reader: any text either parses into cameras or is refused with
// odibr::Error. What parses must also survive odibr's own writer: the text written for it reads
// back into the same cameras (a light field that odibr writes is one it can read).

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "odibr/camera_json.h"
#include "odibr/error.h"

namespace {

// The rays through a few pixels (distortion and projection code) are computed without a crash.
void traceCorners(const odibr::Camera& camera) {
    const double w = camera.width, h = camera.height;
    for (const odibr::Vec2d& px :
         {odibr::Vec2d(0.5, 0.5), odibr::Vec2d(w / 2, h / 2), odibr::Vec2d(w - 0.5, h - 0.5)}) {
        (void)camera.rayDirection(px);
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    odibr::CameraList list;
    try {
        list = odibr::parseCameraList(text, "cameras.json");
    } catch (const odibr::Error&) {
        return 0;
    }
    for (const odibr::CameraEntry& entry : list.cameras) traceCorners(entry.camera);

    const odibr::CameraList again = odibr::parseCameraList(odibr::cameraListText(list), "again");
    if (again.cameras.size() != list.cameras.size()) std::abort();
    for (std::size_t i = 0; i < list.cameras.size(); ++i) {
        const odibr::Camera& a = list.cameras[i].camera;
        const odibr::Camera& b = again.cameras[i].camera;
        if (a.name != b.name || a.width != b.width || a.height != b.height ||
            a.projection != b.projection || a.C != b.C || a.depth_near != b.depth_near ||
            a.depth_far != b.depth_far) {
            std::abort();
        }
    }
    return 0;
}
