// The camera model a rig's cameras share, and its text forms.

#include <charconv>
#include <cmath>
#include <string>

#include "odibr/camera_json.h"
#include "odibr/error.h"
#include "odibr/image_io.h"
#include "odibr/rig.h"

namespace odibr {
namespace {

bool readInt(const std::string& s, int& value) {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    return !s.empty() && ec == std::errc() && end == s.data() + s.size();
}

}  // namespace

Projection parseProjection(const std::string& text, const std::string& field) {
    if (text == "perspective") return Projection::Perspective;
    if (text == "erp" || text == "equirectangular") return Projection::Equirectangular;
    throw Error("", field, text, "expected perspective or erp");
}

Resolution parseResolution(const std::string& text, Projection projection,
                           const std::string& field) {
    Resolution r;
    const auto x = text.find('x');
    bool ok;
    if (x == std::string::npos) {
        ok = readInt(text, r.width);
        r.height = projection == Projection::Equirectangular ? r.width / 2 : r.width;
    } else {
        ok = readInt(text.substr(0, x), r.width) && readInt(text.substr(x + 1), r.height);
    }
    if (!ok || r.width < 1 || r.height < 1 || r.width > kMaxResolution ||
        r.height > kMaxResolution) {
        throw Error(
            "", field, text,
            "expected N or WxH with 1 to " + std::to_string(kMaxResolution) + " pixels a side");
    }
    return r;
}

Camera makeCamera(const CameraSettings& s, const std::string& name, const Vec3d& centre,
                  const Mat3d& R_wc) {
    const std::string resolution = std::to_string(s.width) + "x" + std::to_string(s.height);
    if (s.width < 1 || s.height < 1 || s.width > kMaxResolution || s.height > kMaxResolution) {
        throw Error("", "resolution", resolution,
                    "expected 1 to " + std::to_string(kMaxResolution) + " pixels a side");
    }
    if (std::size_t(s.width) * std::size_t(s.height) > kMaxImagePixels) {
        throw Error(
            "", "resolution", resolution,
            "more than the " + std::to_string(kMaxImagePixels) + " pixels an image may have");
    }
    if (!(s.depth_near > 0) || !(s.depth_near < s.depth_far) || !std::isfinite(s.depth_far)) {
        throw Error("", "depth range",
                    std::to_string(s.depth_near) + "," + std::to_string(s.depth_far),
                    "expected 0 < near < far");
    }
    Camera c;
    c.name = name;
    c.projection = s.projection;
    c.width = s.width;
    c.height = s.height;
    if (s.projection == Projection::Perspective) {
        if (!(s.fov_deg > 0 && s.fov_deg < 180)) {
            throw Error("", "fov", std::to_string(s.fov_deg), "expected 0 < degrees < 180");
        }
        c.fx = c.fy = 0.5 * s.width / std::tan(radians(0.5 * s.fov_deg));
        c.cx = 0.5 * s.width;
        c.cy = 0.5 * s.height;
    }
    c.R_wc = R_wc;
    c.C = centre;
    c.depth_near = s.depth_near;
    c.depth_far = s.depth_far;
    return c;
}

}  // namespace odibr
