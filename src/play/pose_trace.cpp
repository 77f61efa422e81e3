// MPEG pose traces: X,Y,Z,Yaw,Pitch,Roll per line.

#include <cmath>
#include <fstream>
#include <sstream>

#include "odibr/error.h"
#include "odibr/play.h"

namespace odibr {

namespace {

constexpr std::size_t kMaxPoses = 10'000'000;

std::string trimmed(const std::string& text) {
    const auto first = text.find_first_not_of(" \t\r");
    if (first == std::string::npos) return "";
    return text.substr(first, text.find_last_not_of(" \t\r") - first + 1);
}

bool parseNumbers(const std::string& line, double* values) {
    std::stringstream in(line);
    std::string field;
    int n = 0;
    while (std::getline(in, field, ',')) {
        if (n == 6) return false;
        const std::string f = trimmed(field);
        std::size_t used = 0;
        try {
            values[n] = std::stod(f, &used);
        } catch (const std::exception&) {
            return false;
        }
        if (used != f.size() || !std::isfinite(values[n])) return false;
        ++n;
    }
    return n == 6;
}

}  // namespace

std::vector<Pose> readPoseTrace(const std::filesystem::path& file) {
    std::ifstream in(file);
    if (!in) throw Error(file.string(), "", "", "cannot read pose trace");
    return readPoseTrace(in, file.string());
}

std::vector<Pose> readPoseTrace(std::istream& in, const std::string& file) {
    std::vector<Pose> poses;
    std::string line;
    for (std::size_t number = 1; std::getline(in, line); ++number) {
        const std::string text = trimmed(line);
        if (text.empty()) continue;
        double v[6];
        if (!parseNumbers(text, v)) {
            if (poses.empty() && number == 1) continue;  // the header
            throw Error(file, "line " + std::to_string(number),
                        text.size() > 60 ? text.substr(0, 57) + "..." : text,
                        "expected six numbers X,Y,Z,Yaw,Pitch,Roll");
        }
        if (poses.size() == kMaxPoses) {
            throw Error(file, "", "", "more than " + std::to_string(kMaxPoses) + " poses");
        }
        poses.push_back({Vec3d(v[0], v[1], v[2]), {v[3], v[4], v[5]}});
    }
    if (poses.empty()) throw Error(file, "", "", "no poses");
    return poses;
}

Camera cameraAtPose(const Camera& model, const Pose& pose, const std::string& name) {
    Camera camera = model;
    camera.name = name;
    camera.C = pose.position;
    camera.R_wc = worldFromCameraFromMpeg(pose.angles);
    return camera;
}

Camera cameraMovedBy(const Camera& camera, const Pose& pose) {
    const YawPitchRoll own = mpegFromWorldFromCamera(camera.R_wc);
    const YawPitchRoll sum{own.yaw_deg + pose.angles.yaw_deg, own.pitch_deg + pose.angles.pitch_deg,
                           own.roll_deg + pose.angles.roll_deg};
    return cameraAtPose(camera, {camera.C + pose.position, sum}, camera.name);
}

}  // namespace odibr
