#include "data.h"

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <numeric>

#include "odibr/error.h"
#include "odibr/image_io.h"
#include "odibr/metrics.h"

#ifndef ODIBR_SOURCE_DIR
#define ODIBR_SOURCE_DIR "."
#endif

namespace odibr::bench {

namespace fs = std::filesystem;

namespace {

bool holdsLightField(const fs::path& dir) {
    std::error_code ec;
    return fs::is_regular_file(dir / "cameras.json", ec) ||
           (dir.extension() == ".json" && fs::is_regular_file(dir, ec));
}

}  // namespace

fs::path findLightField(const char* env, const std::vector<std::string>& candidates) {
    if (const char* named = env ? std::getenv(env) : nullptr; named && *named) {
        if (!holdsLightField(named)) {
            throw Error(named, env, named, "no cameras.json there");
        }
        return named;
    }
    for (const std::string& candidate : candidates) {
        const fs::path path(candidate);
        if (holdsLightField(path)) return path;
        if (path.is_relative() && holdsLightField(fs::path(ODIBR_SOURCE_DIR) / path)) {
            return (fs::path(ODIBR_SOURCE_DIR) / path).lexically_normal();
        }
    }
    std::string tried;
    for (const std::string& c : candidates) tried += (tried.empty() ? "" : ", ") + c;
    throw Error("", "light field", tried, "none of these holds a cameras.json");
}

std::optional<fs::path> gtFolderOf(const fs::path& dir) {
    const fs::path base = dir.extension() == ".json" ? dir.parent_path() : dir;
    if (holdsLightField(base / "gt")) return base / "gt";
    return std::nullopt;
}

LightField synthesizeLightField(const SynthScene& scene, const std::vector<Camera>& cameras,
                                int samples, const std::string& content_name) {
    LightField lf;
    lf.content_name = content_name;
    double near = std::numeric_limits<double>::infinity(), far = 0;
    for (const Camera& camera : cameras) {
        View view;
        view.entry.camera = camera;
        Image color;
        renderView(scene, camera, samples, color, view.depth);
        // Through 8-bit sRGB codes, as a light field on disk stores colour.
        Image encoded = srgbEncoded(color);
        for (float& v : encoded.pixels) v = float(quantize8(v)) / 255.0f;
        view.color = srgbDecoded(encoded);
        for (float z : view.depth.pixels) {
            if (z > 0) {
                near = std::min(near, double(z));
                far = std::max(far, double(z));
            } else {
                ++view.invalid_depth;
            }
        }
        view.entry.has_invalid_depth = view.invalid_depth > 0;
        view.entry.depth_is_distance = camera.projection == Projection::Equirectangular;
        lf.views.push_back(std::move(view));
    }
    if (!(near < far)) far = near * (1 + 1e-6);
    for (View& view : lf.views) {
        view.entry.camera.depth_near = near;
        view.entry.camera.depth_far = far;
    }
    return lf;
}

std::size_t lightFieldBytes(const LightField& light_field) {
    std::size_t bytes = 0;
    for (const View& v : light_field.views) {
        bytes += (v.color.pixels.size() + v.depth.pixels.size()) * sizeof(float);
    }
    return bytes;
}

LightField nearestInputs(const LightField& light_field, const Camera& view, std::size_t count) {
    const std::size_t n = light_field.views.size();
    LightField subset;
    subset.dir = light_field.dir;
    subset.content_name = light_field.content_name;
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    if (count > 0 && count < n) {
        const Vec3d axis = view.axis();
        std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
            const Camera &ca = light_field.views[a].camera(), &cb = light_field.views[b].camera();
            const double da = ca.axis().dot(axis), db = cb.axis().dot(axis);
            if (da != db) return da > db;
            return (ca.C - view.C).norm() < (cb.C - view.C).norm();
        });
        order.resize(count);
        std::sort(order.begin(), order.end());
    }
    for (std::size_t i : order) subset.views.push_back(light_field.views[i]);
    return subset;
}

std::vector<std::size_t> centreViewIndices(const std::vector<Camera>& views,
                                           const Vec3d& rig_centre) {
    std::vector<std::size_t> indices;
    for (std::size_t i = 0; i < views.size(); ++i) {
        if ((views[i].C - rig_centre).norm() < 1e-3) indices.push_back(i);
    }
    return indices;
}

}  // namespace odibr::bench
