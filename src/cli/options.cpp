#include "options.h"

#include <cmath>
#include <sstream>

#include "odibr/error.h"

namespace odibr::cli {

CameraSettings cameraSettingsOf(const std::string& projection, const std::string& resolution,
                                double fov_deg) {
    CameraSettings settings;
    settings.projection = parseProjection(projection, "--projection");
    const Resolution res = parseResolution(resolution, settings.projection, "--res");
    settings.width = res.width;
    settings.height = res.height;
    settings.fov_deg = fov_deg;
    return settings;
}

std::unique_ptr<tbb::global_control> limitThreads(int threads) {
    if (threads < 0) {
        throw Error("", "--threads", std::to_string(threads), "expected 0 (all cores) or more");
    }
    if (threads == 0) return nullptr;
    return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                 std::size_t(threads));
}

std::vector<std::string> splitList(const std::string& text) {
    std::vector<std::string> items;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
        if (!item.empty()) items.push_back(item);
    }
    return items;
}

double parseRadius(const std::string& text) {
    if (text == "auto") return 0.0;
    std::size_t used = 0;
    double value = 0;
    try {
        value = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != text.size() || !std::isfinite(value) || value <= 0) {
        throw Error("", "--radius", text, "expected auto or a positive number of metres");
    }
    return value;
}

}  // namespace odibr::cli
