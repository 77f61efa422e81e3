#include "options.h"

#include <cmath>
#include <map>
#include <sstream>

#include "odibr/camera_json.h"
#include "odibr/error.h"
#include "odibr/lightfield.h"
#include "odibr/yuv.h"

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

namespace {

template <typename T>
T parsed(const std::optional<T>& value, const char* flag, const std::string& text,
         const char* expected) {
    if (!value) throw Error("", flag, text, expected);
    return *value;
}

}  // namespace

Method parseMethod(const std::string& text) {
    return parsed(methodFromName(text), "--method", text, "expected ray or warp");
}

Falloff parseFalloff(const std::string& text) {
    return parsed(falloffFromName(text), "--falloff", text, "expected gaussian or linear");
}

Rounding parseRounding(const std::string& text) {
    return parsed(roundingFromName(text), "--rounding", text, "expected nearest, four or hybrid");
}

Inpaint parseInpaint(const std::string& text) {
    return parsed(inpaintFromName(text), "--inpaint", text, "expected none or depth");
}

ViewDependent parseViewDependent(const std::string& text) {
    return parsed(viewDependentFromName(text), "--view-dependent", text,
                  "expected auto, on or off");
}

DepthRepair parseDepthRepair(const std::string& text) {
    return parsed(depthRepairFromName(text), "--depth-repair", text, "expected auto, on or off");
}

std::size_t parseMemorySize(const std::string& text) {
    if (text.empty()) return 0;
    std::size_t used = 0;
    double value = -1;
    try {
        value = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    const std::string unit = text.substr(used);
    const double scale = unit.empty()  ? 1.0
                         : unit == "K" ? 1024.0
                         : unit == "M" ? 1024.0 * 1024
                         : unit == "G" ? 1024.0 * 1024 * 1024
                                       : -1.0;
    if (used == 0 || scale < 0 || !(value > 0) || !std::isfinite(value)) {
        throw Error("", "--max-memory", text, "expected a size such as 512M or 8G");
    }
    return std::size_t(value * scale);
}

void addInputFaultOptions(CLI::App& sub, InputFaults& f) {
    sub.add_option("--depth-blur", f.depth_blur_px,
                   "Input faults: soft depth edges, a Gaussian blur of inverse depth (sigma, px)");
    sub.add_option("--depth-noise", f.depth_noise,
                   "Input faults: relative depth noise (standard deviation, e.g. 0.005)");
    sub.add_option("--depth-levels", f.depth_levels,
                   "Input faults: depth quantised to N levels of inverse depth (1024 = 10 bits)");
    sub.add_option("--depth-shift-every", f.depth_shift_every,
                   "Input faults: every k-th camera's depth one pixel to the right of its colour");
    sub.add_option("--color-noise", f.color_noise,
                   "Input faults: sRGB colour noise (standard deviation, fraction of full scale)");
    sub.add_option("--fault-seed", f.seed, "Input faults: the seed of their noise")
        ->capture_default_str();
}

std::string flagOf(const std::string& field) {
    static const std::map<std::string, std::string> flags = {
        {"zband", "--zband"},
        {"window.radius", "--radius"},
        {"edge_samples_per_axis", "--edge-samples"},
        {"edge_subdivision", "--edge-subdivision"},
        {"threads", "--threads"},
        {"max_memory_bytes", "--max-memory"},
        {"out", "--out"},
        {"k", "--k"},
        {"max_dist", "--max-dist"},
        {"depth_blur_px", "--depth-blur"},
        {"depth_noise", "--depth-noise"},
        {"depth_levels", "--depth-levels"},
        {"depth_shift_every", "--depth-shift-every"},
        {"color_noise", "--color-noise"},
        {"center", "--center"},
        {"tiles", "--tiles"},
        {"disk_pattern", "--debug disk-pattern"},
        {"blender", "--blender"},
        {"samples", "--samples"},
        {"background_depth", "--background"},
    };
    const auto it = flags.find(field);
    return it == flags.end() ? field : it->second;
}

std::size_t framesOfLightField(const std::filesystem::path& dir_or_file) {
    const std::filesystem::path camera_file = cameraFileOf(dir_or_file);
    const CameraList list = readCameraList(camera_file);
    const CameraEntry& first = list.cameras.front();
    if (!isYuvFile(first.color_file)) {
        return std::size_t(list.frames);
    }
    const YuvFormat format{first.camera.width, first.camera.height, first.bit_depth_color,
                           first.color_chroma};
    return yuvFrameCount(colorFileOf(camera_file.parent_path(), first), format);
}

FrameRange parseFrameRange(const std::string& text, std::size_t available) {
    if (text.empty()) return {0, available};
    const std::vector<std::string> parts = splitList(text, ':');
    std::size_t start = 0, count = 0;
    try {
        if (parts.size() != 2) throw std::invalid_argument(text);
        std::size_t used = 0;
        start = std::stoul(parts[0], &used);
        if (used != parts[0].size()) throw std::invalid_argument(text);
        count = std::stoul(parts[1], &used);
        if (used != parts[1].size() || count == 0) throw std::invalid_argument(text);
    } catch (const std::exception&) {
        throw Error("", "--frames", text, "expected START:COUNT with COUNT >= 1");
    }
    if (start + count > available) {
        throw Error("", "--frames", text,
                    "the light field has " + std::to_string(available) +
                        (available == 1 ? " frame" : " frames"));
    }
    return {start, count};
}

std::vector<std::string> splitList(const std::string& text, char separator) {
    std::vector<std::string> items;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, separator)) {
        if (!item.empty()) items.push_back(item);
    }
    return items;
}

std::optional<double> positiveNumber(const std::string& text) {
    std::size_t used = 0;
    double value = 0;
    try {
        value = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != text.size() || !std::isfinite(value) || !(value > 0)) return std::nullopt;
    return value;
}

double parseRadius(const std::string& text) {
    if (text == "auto") return 0.0;
    const std::optional<double> value = positiveNumber(text);
    if (!value) throw Error("", "--radius", text, "expected auto or a positive number of metres");
    return *value;
}

}  // namespace odibr::cli
