// The analysis on disk: per camera with flagged pixels its flag, parallax depth, confidence
// and a false-colour overview, and layers.json listing every camera.

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "odibr/atomic_file.h"
#include "odibr/error.h"
#include "odibr/image_io.h"
#include "odibr/view_dependent.h"

namespace odibr {

namespace fs = std::filesystem;

namespace {

constexpr const char* kIndexFile = "layers.json";

struct LayerFiles {
    std::string flag, depth, confidence, overview;
};
LayerFiles layerFilesOf(const std::string& name) {
    return {name + "_vd_flag.png", name + "_vd_depth.exr", name + "_vd_confidence.exr",
            name + "_vd_overview.png"};
}

// The camera's colour dimmed, flagged pixels tinted from red (near) to blue (far) by parallax
// depth over the camera's own depth range.
Image overviewOf(const View& view, const ParallaxLayer& layer) {
    const Image& c = view.color;
    Image out(c.width, c.height, 3);
    float near = 0, far = 0;
    for (std::size_t p = 0; p < c.pixelCount(); ++p) {
        const float z = layer.depth.pixels[p];
        if (layer.flag.pixels[p] > 0 && z > 0) {
            near = near > 0 ? std::min(near, z) : z;
            far = std::max(far, z);
        }
    }
    for (std::size_t p = 0; p < c.pixelCount(); ++p) {
        float* o = &out.pixels[3 * p];
        for (int k = 0; k < 3; ++k)
            o[k] = 0.35f * linearToSrgb(std::clamp(c.pixels[3 * p + k], 0.f, 1.f));
        if (!(layer.flag.pixels[p] > 0)) continue;
        const float t = far > near ? (layer.depth.pixels[p] - near) / (far - near) : 0.5f;
        const float tint[3] = {1 - t, 0.3f, t};
        for (int k = 0; k < 3; ++k) o[k] = 0.4f * o[k] + 0.6f * tint[k];
    }
    return out;
}

Image readLayerImage(const fs::path& file, const Camera& camera, int channels, const char* what) {
    const std::string field = "camera '" + camera.name + "' " + what;
    if (!fs::exists(file)) throw Error(file.string(), field, "", "missing file");
    StoredImage stored = readImageFile(file, field);
    const Image& image = stored.image;
    if (image.width != camera.width || image.height != camera.height) {
        throw Error(file.string(), field,
                    std::to_string(image.width) + "x" + std::to_string(image.height),
                    "expected the camera's " + std::to_string(camera.width) + "x" +
                        std::to_string(camera.height));
    }
    if (image.channels < channels) {
        throw Error(file.string(), field, std::to_string(image.channels) + " channels",
                    "expected " + std::to_string(channels));
    }
    if (image.channels == channels) return stored.image;
    Image out(image.width, image.height, channels);
    for (std::size_t p = 0; p < image.pixelCount(); ++p) {
        for (int k = 0; k < channels; ++k) {
            out.pixels[p * channels + k] = image.pixels[p * image.channels + k];
        }
    }
    return out;
}

}  // namespace

void writeParallaxLayers(const fs::path& dir, const LightField& light_field,
                         const std::vector<ParallaxLayer>& layers) {
    fs::create_directories(dir);
    nlohmann::json cameras = nlohmann::json::array();
    for (std::size_t i = 0; i < light_field.views.size(); ++i) {
        const View& view = light_field.views[i];
        const std::string& name = view.camera().name;
        const bool flagged = i < layers.size() && !layers[i].empty() && layers[i].flaggedPixels();
        nlohmann::json entry = {{"name", name}, {"flagged_fraction", 0.0}};
        if (flagged) {
            const ParallaxLayer& layer = layers[i];
            const LayerFiles files = layerFilesOf(name);
            writeImageFile(dir / files.flag, layer.flag, SampleType::Uint8);
            writeImageFile(dir / files.depth, layer.depth, SampleType::Float);
            writeImageFile(dir / files.confidence, layer.confidence, SampleType::Float);
            writeImageFile(dir / files.overview, overviewOf(view, layer), SampleType::Uint8);
            entry["flagged_fraction"] =
                double(layer.flaggedPixels()) / double(layer.flag.pixelCount());
            entry["flag"] = files.flag;
            entry["depth"] = files.depth;
            entry["confidence"] = files.confidence;
            entry["overview"] = files.overview;
        }
        cameras.push_back(entry);
    }
    writeTextAtomically(dir / kIndexFile, nlohmann::json{{"cameras", cameras}}.dump(2) + "\n");
}

std::vector<ParallaxLayer> readParallaxLayers(const fs::path& dir, const LightField& light_field) {
    const fs::path index = dir / kIndexFile;
    std::ifstream in(index);
    if (!in) throw Error(index.string(), "", "", "cannot open the analysis index");
    nlohmann::json json;
    try {
        in >> json;
    } catch (const nlohmann::json::exception& e) {
        throw Error(index.string(), "", "", std::string("not valid JSON: ") + e.what());
    }
    if (!json.contains("cameras") || !json["cameras"].is_array())
        throw Error(index.string(), "cameras", "", "expected an array of cameras");
    std::vector<ParallaxLayer> layers(light_field.views.size());
    for (std::size_t i = 0; i < light_field.views.size(); ++i) {
        const Camera& camera = light_field.views[i].camera();
        const auto& list = json["cameras"];
        const auto it = std::find_if(list.begin(), list.end(), [&](const nlohmann::json& e) {
            return e.is_object() && e.value("name", "") == camera.name;
        });
        if (it == list.end())
            throw Error(index.string(), "cameras", camera.name, "the camera is not analysed here");
        if (!it->contains("flag")) continue;
        const auto file = [&](const char* key) {
            if (!(*it)[key].is_string())
                throw Error(index.string(), "camera '" + camera.name + "' " + key, "",
                            "expected a file name");
            return dir / (*it)[key].get<std::string>();
        };
        ParallaxLayer& layer = layers[i];
        layer.flag = readLayerImage(file("flag"), camera, 1, "flag");
        layer.depth = readLayerImage(file("depth"), camera, 1, "parallax depth");
        layer.confidence = readLayerImage(file("confidence"), camera, 2, "confidence");
        for (float& f : layer.flag.pixels) f = f >= 0.5f ? 1.0f : 0.0f;
    }
    return layers;
}

}  // namespace odibr
