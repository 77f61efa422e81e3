// Fuzzes the pose-trace reader: any text either yields poses or is refused with odibr::Error;
// every pose it yields places a camera with a finite rotation.

#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "odibr/error.h"
#include "odibr/play.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
    std::vector<odibr::Pose> poses;
    try {
        poses = odibr::readPoseTrace(in, "trace.csv");
    } catch (const odibr::Error&) {
        return 0;
    }
    if (poses.empty()) std::abort();
    odibr::Camera model;
    model.width = 4;
    model.height = 4;
    model.fx = model.fy = 4;
    model.cx = model.cy = 2;
    for (const odibr::Pose& pose : poses) {
        const odibr::Camera camera = odibr::cameraAtPose(model, pose, "frame");
        if (!camera.R_wc.allFinite() || !camera.C.allFinite()) std::abort();
    }
    return 0;
}
