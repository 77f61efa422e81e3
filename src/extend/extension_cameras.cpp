// The extension cameras at the covering's points: their projections, names and files.

#include <algorithm>
#include <cstdio>

#include "odibr/cube_faces.h"
#include "odibr/error.h"
#include "odibr/extend.h"
#include "odibr/film.h"
#include "odibr/rig.h"

namespace odibr {

namespace {

std::string pointName(std::size_t index, std::size_t count) {
    // As many digits as the last index needs, at least four, so that names sort in order.
    const std::size_t digits =
        std::max<std::size_t>(4, std::to_string(count > 0 ? count - 1 : 0).size());
    const std::string number = std::to_string(index);
    return "e" + std::string(digits > number.size() ? digits - number.size() : 0, '0') + number;
}

CameraEntry entryOf(const Camera& camera) {
    CameraEntry entry;
    entry.camera = camera;
    const FilmFiles files = filmFilesOf(camera.name);
    entry.color_file = files.color;
    entry.depth_file = files.depth;
    entry.bit_depth_color = 8;
    entry.has_invalid_depth = true;  // holes have depth 0
    return entry;
}

}  // namespace

ExtensionProjection parseExtensionProjection(const std::string& text, const std::string& field) {
    if (text == "erp" || text == "equirectangular") return ExtensionProjection::Erp;
    if (text == "cubemap") return ExtensionProjection::Cubemap;
    if (text == "perspective") return ExtensionProjection::Perspective;
    throw Error("", field, text, "expected erp, cubemap or perspective");
}

const char* extensionProjectionName(ExtensionProjection projection) {
    switch (projection) {
        case ExtensionProjection::Erp:
            return "erp";
        case ExtensionProjection::Cubemap:
            return "cubemap";
        case ExtensionProjection::Perspective:
            return "perspective";
    }
    return "";
}

void parseExtensionResolution(const std::string& text, ExtensionCameraSettings& settings,
                              const std::string& field) {
    const bool erp = settings.projection == ExtensionProjection::Erp;
    const Resolution r =
        parseResolution(text, erp ? Projection::Equirectangular : Projection::Perspective, field);
    if (settings.projection == ExtensionProjection::Cubemap && r.width != r.height) {
        throw Error("", field, text, "a cubemap face is square: expected N or NxN");
    }
    settings.width = r.width;
    settings.height = r.height;
}

int camerasPerPoint(ExtensionProjection projection) {
    return projection == ExtensionProjection::Cubemap ? 6 : 1;
}

std::vector<CameraEntry> extensionCameras(const std::vector<Vec3d>& points,
                                          const ExtensionCameraSettings& settings) {
    CameraSettings model;
    model.width = settings.width;
    model.height = settings.height;
    model.depth_near = settings.depth_near;
    model.depth_far = settings.depth_far;
    model.projection = settings.projection == ExtensionProjection::Erp ? Projection::Equirectangular
                                                                       : Projection::Perspective;
    model.fov_deg = settings.projection == ExtensionProjection::Cubemap ? 90.0 : settings.fov_deg;
    std::vector<CameraEntry> cameras;
    cameras.reserve(points.size() * std::size_t(camerasPerPoint(settings.projection)));
    for (std::size_t i = 0; i < points.size(); ++i) {
        const Camera camera = makeCamera(model, pointName(i, points.size()), points[i],
                                         rotationLookingAlong(Vec3d::UnitX()));
        if (settings.projection != ExtensionProjection::Cubemap) {
            cameras.push_back(entryOf(camera));
            continue;
        }
        for (const Camera& face : cubeFaceCameras(camera, settings.width))
            cameras.push_back(entryOf(face));
    }
    return cameras;
}

std::uint64_t estimatedStorageBytes(std::size_t points, const ExtensionCameraSettings& settings) {
    constexpr std::uint64_t kBytesPerPixel = 3 + 4;  // 8-bit RGB, float depth
    return std::uint64_t(points) * std::uint64_t(camerasPerPoint(settings.projection)) *
           std::uint64_t(settings.width) * std::uint64_t(settings.height) * kBytesPerPixel;
}

std::string storageText(std::uint64_t bytes) {
    const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB"};
    double value = double(bytes);
    int unit = 0;
    while (value >= 1000 && unit < 5) {
        value /= 1000;
        ++unit;
    }
    char text[32];
    std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : "%.1f %s", value, units[unit]);
    return text;
}

}  // namespace odibr
