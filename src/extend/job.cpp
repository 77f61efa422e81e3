#include "job.h"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <iterator>

#include "odibr/atomic_file.h"
#include "odibr/error.h"

namespace odibr {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kJobFormat = "odibr extend job 1";

std::string fnv1a(const std::string& text) {
    std::uint64_t hash = 14695981039346656037ull;
    for (const char c : text) {
        hash ^= std::uint8_t(c);
        hash *= 1099511628211ull;
    }
    char out[17];
    std::snprintf(out, sizeof out, "%016" PRIx64, hash);
    return out;
}

json vec(const Vec3d& v) {
    return {v.x(), v.y(), v.z()};
}

// The first key (dotted path) where two definitions differ.
std::string firstDifference(const json& a, const json& b, const std::string& path) {
    if (a.is_object() && b.is_object()) {
        // Settings before the camera list they produce, which differs whenever they do.
        std::vector<std::string> keys;
        for (const auto& item : a.items()) keys.push_back(item.key());
        std::stable_partition(keys.begin(), keys.end(),
                              [](const std::string& k) { return k != "cameras"; });
        for (const std::string& key : keys) {
            const json& value = a.at(key);
            const std::string where = path.empty() ? key : path + "." + key;
            if (!b.contains(key)) return where;
            if (value != b.at(key)) return firstDifference(value, b.at(key), where);
        }
        for (const auto& [key, value] : b.items()) {
            if (!a.contains(key)) return path.empty() ? key : path + "." + key;
        }
    }
    return path;
}

std::string shortDump(const json& value) {
    const std::string text = value.dump();
    return text.size() > 60 ? text.substr(0, 57) + "..." : text;
}

std::string readWhole(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw Error(file.string(), "", "", "cannot read file");
    return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

ExtendJob planJob(const ExtendOptions& options, const LightField& inputs) {
    ExtendJob job;
    const std::vector<Camera> input_cameras = inputs.cameras();
    Volume volume = options.volume;
    if (!options.centre_given) volume.centre = rigCentre(input_cameras);
    job.centre = volume.centre;

    ExtensionCameraSettings settings = options.cameras;
    if (!options.depth_range_given) {
        settings.depth_near = input_cameras.front().depth_near;
        settings.depth_far = input_cameras.front().depth_far;
        for (const Camera& c : input_cameras) {
            settings.depth_near = std::min(settings.depth_near, c.depth_near);
            settings.depth_far = std::max(settings.depth_far, c.depth_far);
        }
    }
    job.covering = coverVolume(volume, options.covering);
    job.cameras = extensionCameras(job.covering.points, settings);
    job.content_name = "extension of " + (inputs.content_name.empty() ? std::string("light field")
                                                                      : inputs.content_name);

    const DiskWindow& window = options.render.blend.window;
    if (window.radius > 0) {
        job.radius.radius = window.radius;
    } else {
        job.radius = chooseAutoRadius(input_cameras, camerasOf(job.cameras), window.falloff);
    }

    CameraList input_list;
    input_list.content_name = inputs.content_name;
    for (const View& v : inputs.views) input_list.cameras.push_back(v.entry);
    CameraList planned;
    planned.content_name = job.content_name;
    planned.cameras = job.cameras;

    json& d = job.definition;
    d["format"] = kJobFormat;
    d["input"] = {{"content_name", inputs.content_name},
                  {"cameras", inputs.views.size()},
                  {"fingerprint", fnv1a(cameraListText(input_list))}};
    d["volume"] = {{"shape", volumeSpecText(volume)}, {"centre", vec(volume.centre)}};
    d["covering"] = {{"lattice", latticeName(options.covering.lattice)},
                     {"max_dist", options.covering.max_dist},
                     {"k", options.covering.k},
                     {"arrangement", job.covering.arrangement},
                     {"spacing", job.covering.spacing}};
    d["projection"] = extensionProjectionName(settings.projection);
    d["resolution"] = {settings.width, settings.height};
    if (settings.projection == ExtensionProjection::Perspective) d["fov"] = settings.fov_deg;
    d["render"] = {{"falloff", falloffName(window.falloff)},
                   {"radius", job.radius.radius},
                   {"radius_auto", !(window.radius > 0)},
                   {"zband", options.render.blend.zband},
                   {"edge_samples", options.render.edge_samples_per_axis},
                   {"edge_subdivision", options.render.edge_subdivision}};
    d["cameras"] = json::parse(cameraListText(planned));
    job.fingerprint = fnv1a(d.dump());
    return job;
}

void claimJobFile(const fs::path& dir, const ExtendJob& job) {
    const fs::path file = dir / kJobFile;
    if (!fs::exists(file)) {
        writeTextAtomically(file, job.definition.dump(1) + "\n");
        return;
    }
    json stored;
    try {
        stored = json::parse(readWhole(file));
    } catch (const json::exception&) {
        throw Error(file.string(), "", "", "not a job file of odibr extend (malformed JSON)");
    }
    if (stored == job.definition) return;
    const std::string key = firstDifference(job.definition, stored, "");
    json::json_pointer pointer;
    std::string where = key;
    for (std::size_t dot; (dot = where.find('.')) != std::string::npos;
         where = where.substr(dot + 1)) {
        pointer /= where.substr(0, dot);
    }
    pointer /= where;
    const std::string value = stored.contains(pointer) ? shortDump(stored.at(pointer)) : "";
    throw Error(file.string(), key, value,
                "the folder holds a different extension job; use another --out, or the job's "
                "own settings");
}

ExtendJob readJobFile(const fs::path& dir) {
    const fs::path file = dir / kJobFile;
    if (!fs::exists(file)) throw Error(file.string(), "", "", "no extension job in this folder");
    ExtendJob job;
    try {
        job.definition = json::parse(readWhole(file));
    } catch (const json::exception&) {
        throw Error(file.string(), "", "", "not a job file of odibr extend (malformed JSON)");
    }
    const json& d = job.definition;
    if (!d.is_object() || d.value("format", "") != kJobFormat || !d.contains("cameras")) {
        throw Error(file.string(), "format", "", "not a job file of odibr extend");
    }
    const CameraList list = parseCameraList(d.at("cameras").dump(), file.string());
    job.cameras = list.cameras;
    job.content_name = list.content_name;
    job.fingerprint = fnv1a(d.dump());
    return job;
}

CameraList extendedCameraList(const ExtendJob& job) {
    CameraList list;
    list.content_name = job.content_name;
    list.cameras = job.cameras;
    return list;
}

}  // namespace odibr
