// Ground-truth view sets for a synthetic light field: the dissertation's protocols (four
// directions at the rig centre; rings inside the rig with one fixed rotation) and any rig or
// camera file.

#include <algorithm>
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

std::vector<Camera> gtViews(const std::string& spec, const std::vector<Camera>& rig,
                            const CameraSettings& settings) {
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
        if (part == "default" || part == "centre" || part == "center") {
            append(centreViews(centre, settings));
        }
        if (part == "default" || part == "rings") {
            append(ringViews(centre, radius, settings));
        } else if (json) {
            for (const CameraEntry& entry : readCameraList(part).cameras) {
                views.push_back(entry.camera);
            }
        } else if (part != "none" && part != "centre" && part != "center") {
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
