// Ground-truth view sets for a synthetic light field: the dissertation's protocols (four
// directions at the rig centre; rings inside the rig with one fixed rotation), views that
// face the scene's point of interest, and any rig or camera file.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "odibr/camera_json.h"
#include "odibr/error.h"
#include "odibr/lightfield.h"
#include "odibr/synth.h"

namespace odibr {

std::vector<Camera> centreViews(const Vec3d& centre, const CameraSettings& settings) {
    const std::pair<const char*, Vec3d> directions[] = {{"A_front", Vec3d::UnitX()},
                                                        {"A_left", Vec3d::UnitY()},
                                                        {"A_back", -Vec3d::UnitX()},
                                                        {"A_right", -Vec3d::UnitY()}};
    std::vector<Camera> views;
    for (const auto& [name, axis] : directions) {
        views.push_back(makeCamera(settings, name, centre, rotationLookingAlong(axis)));
    }
    return views;
}

std::vector<Camera> ringViews(const Vec3d& centre, double rig_radius,
                              const CameraSettings& settings) {
    std::vector<Camera> views;
    for (int percent : {25, 50, 75}) {
        for (int azimuth : {45, 135, 225, 315}) {
            const double r = rig_radius * percent / 100, a = radians(azimuth);
            char name[32];
            std::snprintf(name, sizeof name, "ring%02d_az%03d", percent, azimuth);
            views.push_back(makeCamera(settings, name,
                                       centre + r * Vec3d(std::cos(a), std::sin(a), 0),
                                       rotationLookingAlong(Vec3d::UnitX())));
        }
    }
    return views;
}

namespace {

// A 60° 3:2 pinhole with the focal length, in pixels, that `settings` have at the image
// centre (an equirectangular camera's pixels per radian): the same detail as the rig's views.
CameraSettings facingSettings(const CameraSettings& settings) {
    const double focal = settings.projection == Projection::Perspective
                             ? 0.5 * settings.width / std::tan(radians(0.5 * settings.fov_deg))
                             : settings.width / (2 * kPi);
    CameraSettings s = settings;
    s.projection = Projection::Perspective;
    s.width = std::max(1, int(std::lround(2 * focal * std::tan(radians(30)))));
    s.height = std::max(1, int(std::lround(s.width / 1.5)));
    // makeCamera's focal length from this field of view is `focal` again.
    s.fov_deg = 2 * degrees(std::atan(0.5 * s.width / focal));
    return s;
}

}  // namespace

std::vector<Camera> facingViews(const Vec3d& centre, double rig_radius, const Vec3d& focus,
                                const CameraSettings& settings) {
    const double offset = 0.6 * rig_radius;
    if (!((focus - centre).norm() > offset)) {
        throw Error("", "gt spec", "facing",
                    "the point of interest lies within 0.6 of the rig radius of the rig centre");
    }
    const CameraSettings s = facingSettings(settings);
    const Mat3d centre_view = rotationLookingAlong(focus - centre);
    const Vec3d left = -centre_view.col(0), up = -centre_view.col(1), ahead = centre_view.col(2);
    const std::pair<const char*, Vec3d> offsets[] = {
        {"F0_centre", Vec3d::Zero()}, {"F1_left", offset * left}, {"F2_right", -offset * left},
        {"F3_up", offset * up},       {"F4_down", -offset * up},  {"F5_forward", offset * ahead}};
    std::vector<Camera> views;
    for (const auto& [name, shift] : offsets) {
        const Vec3d position = centre + shift;
        views.push_back(makeCamera(s, name, position, rotationLookingAlong(focus - position)));
    }
    return views;
}

std::vector<Camera> gtViews(const std::string& spec, const std::vector<Camera>& rig,
                            const CameraSettings& settings, const std::optional<Vec3d>& focus) {
    const Vec3d centre = rigCentre(rig);
    double radius = 0;
    for (const Camera& c : rig) radius = std::max(radius, (c.C - centre).norm());

    std::vector<Camera> views;
    auto append = [&](const std::vector<Camera>& more) {
        views.insert(views.end(), more.begin(), more.end());
    };
    std::stringstream in(spec);
    std::string part;
    while (std::getline(in, part, '+')) {
        const bool json = part.size() > 5 && part.compare(part.size() - 5, 5, ".json") == 0;
        if (part == "default") {
            append(centreViews(centre, settings));
            append(ringViews(centre, radius, settings));
            if (focus) append(facingViews(centre, radius, *focus, settings));
        } else if (part == "centre" || part == "center") {
            append(centreViews(centre, settings));
        } else if (part == "rings") {
            append(ringViews(centre, radius, settings));
        } else if (part == "facing") {
            if (!focus) {
                throw Error("", "gt spec", spec,
                            "'facing' needs a scene with a point of interest (focus)");
            }
            append(facingViews(centre, radius, *focus, settings));
        } else if (json) {
            for (const CameraEntry& entry : readCameraList(part).cameras) {
                views.push_back(entry.camera);
            }
        } else if (part != "none") {
            if (part.find(':') == std::string::npos) {
                throw Error("", "gt spec", part,
                            "expected default, centre, rings, facing, none, a FILE.json or a rig "
                            "spec (icosphere:..., uvsphere:..., plane:... or cube:...), joined "
                            "by +");
            }
            append(makeRig(parseRigSpec(part, "gt spec"), settings, centre, "gt"));
        }
    }
    std::set<std::string> names;
    for (const Camera& c : views) {
        if (!names.insert(c.name).second) {
            throw Error("", "gt spec", spec, "two views named '" + c.name + "'");
        }
    }
    return views;
}

}  // namespace odibr
