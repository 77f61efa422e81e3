#include "odibr/camera_json.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>

#include "odibr/atomic_file.h"
#include "odibr/camera_convert.h"
#include "odibr/error.h"
#include "odibr/image_io.h"

namespace odibr {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string shortDump(const json& value) {
    std::string text = value.dump();
    return text.size() > 80 ? text.substr(0, 77) + "..." : text;
}

bool hasControlCharacter(const std::string& text) {
    return std::any_of(text.begin(), text.end(),
                       [](char c) { return (unsigned char)(c) < 0x20 || c == 0x7f; });
}

// Camera names also name files (<Name>_color.png, a render's <Name>.png): one plain file-name
// component.
bool isPlainName(const std::string& name) {
    return !name.empty() && name != "." && name != ".." && !hasControlCharacter(name) &&
           name.find_first_of("/\\") == std::string::npos;
}

// Reads the fields of one camera object and names file, camera and key in every error.
class CameraReader {
  public:
    CameraReader(const std::string& file, const json& object, std::string label)
        : m_file(file), m_object(object), m_label(std::move(label)) {}

    [[nodiscard]] bool has(const char* key) const { return m_object.contains(key); }

    [[nodiscard]] Error error(const char* key, const std::string& reason) const {
        const std::string value = has(key) ? shortDump(m_object.at(key)) : "";
        return Error(m_file, m_label + " " + key, value, reason);
    }

    [[nodiscard]] std::string text(const char* key) const {
        if (!has(key)) throw error(key, "missing key");
        const json& v = m_object.at(key);
        if (!v.is_string()) throw error(key, "expected a string");
        return v.get<std::string>();
    }

    [[nodiscard]] double number(const json& v, const char* key) const {
        if (!v.is_number()) throw error(key, "expected a number");
        const double d = v.get<double>();
        if (!std::isfinite(d)) throw error(key, "not a finite number");
        return d;
    }

    template <int N>
    [[nodiscard]] Eigen::Matrix<double, N, 1> numbers(const char* key) const {
        if (!has(key)) throw error(key, "missing key");
        const json& v = m_object.at(key);
        if (!v.is_array() || v.size() != N) {
            throw error(key, "expected an array of " + std::to_string(N) + " numbers");
        }
        Eigen::Matrix<double, N, 1> out;
        for (int i = 0; i < N; ++i) out[i] = number(v[i], key);
        return out;
    }

    [[nodiscard]] int integer(const char* key, int fallback, int lo, int hi) const {
        if (!has(key)) return fallback;
        const json& v = m_object.at(key);
        const double d = v.is_number() ? v.get<double>() : 0.5;
        if (d != std::floor(d)) throw error(key, "expected an integer");
        if (d < lo || d > hi) {
            throw error(key,
                        "out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
        }
        return int(d);
    }

    [[nodiscard]] bool boolean(const char* key, bool fallback) const {
        if (!has(key)) return fallback;
        const json& v = m_object.at(key);
        if (v.is_boolean()) return v.get<bool>();
        if (v.is_number_integer()) return v.get<long long>() != 0;
        throw error(key, "expected true or false");
    }

    // A file name inside the dataset folder: relative, no "..", no empty name.
    [[nodiscard]] std::string fileName(const char* key) const {
        if (!has(key)) return "";
        const std::string name = text(key);
        const fs::path path(name);
        if (name.empty() || path.is_absolute() || hasControlCharacter(name)) {
            throw error(key, "expected a relative file name");
        }
        for (const auto& part : path) {
            if (part == "..") throw error(key, "file name leaves the dataset folder");
        }
        return name;
    }

  private:
    const std::string& m_file;
    const json& m_object;
    std::string m_label;
};

// Where the parser is in the document ("cameras[3].Position[1]"), so that a syntax error names
// the field it broke; also refuses documents nested deeper than a camera list ever is, and
// duplicate keys (which JSON readers resolve differently).
class JsonPath {
  public:
    explicit JsonPath(const std::string& file) : m_file(file) {}

    void track(int depth, json::parse_event_t event, const json& parsed) {
        using E = json::parse_event_t;
        switch (event) {
            case E::object_start:
            case E::array_start:
                if (depth >= kMaxDepth) {
                    throw Error(m_file, text(), "",
                                "JSON nested deeper than " + std::to_string(kMaxDepth) + " levels");
                }
                m_frames.push_back({event == E::array_start, 0, "", {}});
                break;
            case E::key:
                if (!m_frames.empty()) {
                    Frame& f = m_frames.back();
                    f.key = parsed.get<std::string>();
                    if (!f.keys.insert(f.key).second) {
                        throw Error(m_file, text(), "", "duplicate key");
                    }
                }
                break;
            case E::object_end:
            case E::array_end:
                if (!m_frames.empty()) m_frames.pop_back();
                next();
                break;
            case E::value:
                next();
                break;
        }
    }

    [[nodiscard]] std::string text() const {
        std::string out;
        for (const Frame& f : m_frames) {
            if (out.size() > kMaxText) return out + "...";
            if (f.is_array) {
                out += "[" + std::to_string(f.index) + "]";
            } else if (!f.key.empty()) {
                out += (out.empty() ? "" : ".") + f.key.substr(0, kMaxText);
            }
        }
        return out;
    }

  private:
    static constexpr int kMaxDepth = 64;
    static constexpr std::size_t kMaxText = 60;
    struct Frame {
        bool is_array;
        std::size_t index;
        std::string key;
        std::set<std::string> keys;
    };
    void next() {
        if (!m_frames.empty() && m_frames.back().is_array) ++m_frames.back().index;
    }

    const std::string& m_file;
    std::vector<Frame> m_frames;
};

// nlohmann's messages start with "[json.exception.<kind>.<id>] "; the rest is the reason.
Error jsonError(const std::string& file, const std::string& where, const json::exception& e) {
    std::string reason = e.what();
    const auto bracket = reason.find("] ");
    if (bracket != std::string::npos) reason = reason.substr(bracket + 2);
    // "number overflow parsing '1e999'": the value is known, the reason is its range.
    const auto quote = reason.find('\'');
    if (e.id == 406 && quote != std::string::npos && reason.back() == '\'') {
        return Error(file, where, reason.substr(quote + 1, reason.size() - quote - 2),
                     "number out of range");
    }
    return Error(file, where, "", "malformed JSON: " + reason);
}

CameraEntry readCamera(const std::string& file, const json& object, std::size_t index) {
    if (!object.is_object()) {
        throw Error(file, "cameras[" + std::to_string(index) + "]", shortDump(object),
                    "expected an object");
    }
    std::string label = "cameras[" + std::to_string(index) + "]";
    if (object.contains("Name") && object.at("Name").is_string() &&
        isPlainName(object.at("Name").get<std::string>())) {
        label = "camera '" + object.at("Name").get<std::string>() + "'";
    }
    const CameraReader r(file, object, label);

    CameraEntry entry;
    Camera& cam = entry.camera;
    cam.name = r.text("Name");
    if (!isPlainName(cam.name)) {
        throw r.error("Name", "expected a non-empty name without '/', '\\' or control characters");
    }

    const std::string projection = r.text("Projection");
    if (projection == "Perspective") {
        cam.projection = Projection::Perspective;
    } else if (projection == "Equirectangular") {
        cam.projection = Projection::Equirectangular;
    } else {
        throw r.error("Projection", "expected Perspective or Equirectangular");
    }

    const Vec2d resolution = r.numbers<2>("Resolution");
    for (int i = 0; i < 2; ++i) {
        if (resolution[i] != std::floor(resolution[i]) || resolution[i] < 1 ||
            resolution[i] > kMaxResolution) {
            throw r.error("Resolution",
                          "expected two integers in [1, " + std::to_string(kMaxResolution) + "]");
        }
    }
    cam.width = int(resolution[0]);
    cam.height = int(resolution[1]);
    if (std::size_t(cam.width) * std::size_t(cam.height) > kMaxImagePixels) {
        throw r.error("Resolution",
                      "more than " + std::to_string(kMaxImagePixels) + " pixels in one image");
    }

    cam.C = r.numbers<3>("Position");
    const Vec3d rotation = r.numbers<3>("Rotation");
    cam.R_wc = worldFromCameraFromMpeg({rotation[0], rotation[1], rotation[2]});

    const Vec2d range = r.numbers<2>("Depth_range");
    if (!(range[0] > 0) || !(range[0] < range[1])) {
        throw r.error("Depth_range", "expected 0 < near < far");
    }
    cam.depth_near = range[0];
    cam.depth_far = range[1];

    if (cam.projection == Projection::Perspective) {
        const Vec2d focal = r.numbers<2>("Focal");
        if (!(focal[0] > 0) || !(focal[1] > 0))
            throw r.error("Focal", "expected positive focal lengths");
        const Vec2d principal = r.numbers<2>("Principle_point");
        cam.fx = focal[0];
        cam.fy = focal[1];
        cam.cx = principal[0];
        cam.cy = principal[1];
        if (r.has("Distortion")) {
            const auto d = r.numbers<5>("Distortion");
            cam.distortion = {d[0], d[1], d[2], d[3], d[4]};
            if (const auto fold = cam.distortionFold()) {
                char where[64];
                std::snprintf(where, sizeof where, "(%.1f, %.1f)", fold->x(), fold->y());
                throw r.error("Distortion", std::string("the model cannot be inverted at pixel ") +
                                                where +
                                                " (it folds back inside the image, where a pixel "
                                                "would have two rays or none)");
            }
        }
    } else {
        // No default: a partial panorama read as the full sphere would put every pixel in the
        // wrong direction.
        const Vec2d hor = r.numbers<2>("Hor_range");
        const Vec2d ver = r.numbers<2>("Ver_range");
        if (!(hor[0] < hor[1]) || hor[1] - hor[0] > 360) {
            throw r.error("Hor_range", "expected min < max spanning at most 360 degrees");
        }
        if (!(ver[0] < ver[1]) || ver[0] < -90 || ver[1] > 90) {
            throw r.error("Ver_range", "expected -90 <= min < max <= 90");
        }
        cam.hor_min_deg = hor[0];
        cam.hor_max_deg = hor[1];
        cam.ver_min_deg = ver[0];
        cam.ver_max_deg = ver[1];
    }

    entry.bit_depth_color = r.integer("BitDepthColor", 8, 1, 16);
    entry.bit_depth_depth = r.integer("BitDepthDepth", 16, 1, 16);
    entry.has_invalid_depth = r.boolean("HasInvalidDepth", false);
    entry.color_file = r.fileName("NameColor");
    entry.depth_file = r.fileName("NameDepth");
    const auto chroma = [&](const char* key) {
        if (!r.has(key)) return ChromaFormat::Yuv420;
        const std::string v = r.text(key);
        if (v == "YUV420") return ChromaFormat::Yuv420;
        if (v == "YUV400") return ChromaFormat::Yuv400;
        throw r.error(key, "expected YUV420 or YUV400");
    };
    entry.color_chroma = chroma("ColorSpace");
    entry.depth_chroma = chroma("DepthColorSpace");
    if (entry.color_chroma == ChromaFormat::Yuv400) {
        throw r.error("ColorSpace", "colour needs chroma: expected YUV420");
    }
    if (r.has("YuvMatrix")) {
        const std::string v = r.text("YuvMatrix");
        if (v != "BT709" && v != "BT601") throw r.error("YuvMatrix", "expected BT709 or BT601");
        entry.yuv.matrix = v == "BT709" ? YuvMatrix::Bt709 : YuvMatrix::Bt601;
    }
    if (r.has("YuvRange")) {
        const std::string v = r.text("YuvRange");
        if (v != "Limited" && v != "Full") throw r.error("YuvRange", "expected Limited or Full");
        entry.yuv.range = v == "Limited" ? YuvRange::Limited : YuvRange::Full;
    }
    if (r.has("DepthQuantization")) {
        const std::string q = r.text("DepthQuantization");
        if (q == "Inverse") {
            entry.depth_quantization = DepthQuantization::Inverse;
        } else if (q == "Linear") {
            entry.depth_quantization = DepthQuantization::Linear;
        } else {
            throw r.error("DepthQuantization", "expected Inverse or Linear");
        }
    }
    entry.depth_is_distance = cam.projection == Projection::Equirectangular;
    if (r.has("DepthType")) {
        const std::string t = r.text("DepthType");
        if (t != "Planar" && t != "Distance")
            throw r.error("DepthType", "expected Planar or Distance");
        if (cam.projection == Projection::Equirectangular && t == "Planar") {
            throw r.error("DepthType", "equirectangular depth is always a distance");
        }
        entry.depth_is_distance = t == "Distance";
    }
    return entry;
}

}  // namespace

CameraList parseCameraList(const std::string& text, const std::string& file) {
    JsonPath path(file);
    json root;
    try {
        root = json::parse(text, [&path](int depth, json::parse_event_t event, json& parsed) {
            path.track(depth, event, parsed);
            return true;
        });
    } catch (const json::exception& e) {
        throw jsonError(file, path.text(), e);
    }
    if (!root.is_object()) throw Error(file, "", "", "expected a JSON object at the top level");
    if (!root.contains("cameras")) throw Error(file, "cameras", "", "missing key");
    const json& cameras = root.at("cameras");
    if (!cameras.is_array()) throw Error(file, "cameras", shortDump(cameras), "expected an array");
    if (cameras.empty()) throw Error(file, "cameras", "[]", "no cameras");

    CameraList list;
    if (root.contains("Content_name") && root.at("Content_name").is_string()) {
        list.content_name = root.at("Content_name").get<std::string>();
    }
    if (root.contains("Frames_number")) {
        const json& frames = root.at("Frames_number");
        if (!frames.is_number_integer() || frames.get<long long>() < 1 ||
            frames.get<long long>() > (1 << 24)) {
            throw Error(file, "Frames_number", shortDump(frames), "expected a whole number >= 1");
        }
        list.frames = frames.get<int>();
    }
    std::set<std::string> names;
    for (std::size_t i = 0; i < cameras.size(); ++i) {
        CameraEntry entry = readCamera(file, cameras[i], i);
        if (!names.insert(entry.camera.name).second) {
            throw Error(file, "cameras[" + std::to_string(i) + "] Name",
                        "\"" + entry.camera.name + "\"", "duplicate camera name");
        }
        list.cameras.push_back(std::move(entry));
    }
    return list;
}

std::vector<Camera> camerasOf(const std::vector<CameraEntry>& entries) {
    std::vector<Camera> cameras;
    cameras.reserve(entries.size());
    for (const CameraEntry& entry : entries) cameras.push_back(entry.camera);
    return cameras;
}

std::vector<CameraEntry> camerasNamed(std::vector<CameraEntry> entries,
                                      const std::vector<std::string>& names, std::string& unknown) {
    unknown.clear();
    if (names.empty()) return entries;
    std::set<std::string> wanted(names.begin(), names.end());
    std::vector<CameraEntry> kept;
    for (CameraEntry& entry : entries) {
        if (wanted.erase(entry.camera.name)) kept.push_back(std::move(entry));
    }
    if (!wanted.empty()) unknown = *wanted.begin();
    return kept;
}

CameraList readCameraList(const fs::path& file) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
        throw Error(file.string(), "", "",
                    fs::is_directory(file, ec)
                        ? "a folder, not a camera file (name its cameras.json)"
                    : fs::exists(file, ec) ? "not a regular file"
                                           : "file not found");
    }
    const auto bytes = fs::file_size(file, ec);
    if (ec || bytes > kMaxCameraFileBytes) {
        throw Error(file.string(), "", std::to_string(bytes) + " bytes",
                    "larger than " + std::to_string(kMaxCameraFileBytes) + " bytes");
    }
    std::ifstream in(file, std::ios::binary);
    if (!in) throw Error(file.string(), "", "", "cannot open file");
    const std::string text(std::istreambuf_iterator<char>(in), {});
    return parseCameraList(text, file.string());
}

std::string cameraListText(const CameraList& list) {
    json cameras = json::array();
    for (const CameraEntry& entry : list.cameras) {
        const Camera& cam = entry.camera;
        const YawPitchRoll a = mpegAnglesOf(cam.R_wc);
        json c;
        c["Name"] = cam.name;
        c["Position"] = {cam.C.x(), cam.C.y(), cam.C.z()};
        c["Rotation"] = {a.yaw_deg, a.pitch_deg, a.roll_deg};
        c["Depthmap"] = 1;
        c["Background"] = 0;
        c["Depth_range"] = {cam.depth_near, cam.depth_far};
        c["Resolution"] = {cam.width, cam.height};
        if (cam.projection == Projection::Perspective) {
            c["Projection"] = "Perspective";
            c["Focal"] = {cam.fx, cam.fy};
            c["Principle_point"] = {cam.cx, cam.cy};
            if (!cam.distortion.isZero()) {
                const Distortion& d = cam.distortion;
                c["Distortion"] = {d.k1, d.k2, d.p1, d.p2, d.k3};
            }
            if (entry.depth_is_distance) c["DepthType"] = "Distance";
        } else {
            c["Projection"] = "Equirectangular";
            c["Hor_range"] = {cam.hor_min_deg, cam.hor_max_deg};
            c["Ver_range"] = {cam.ver_min_deg, cam.ver_max_deg};
        }
        c["BitDepthColor"] = entry.bit_depth_color;
        c["BitDepthDepth"] = entry.bit_depth_depth;
        c["HasInvalidDepth"] = entry.has_invalid_depth;
        if (entry.depth_quantization == DepthQuantization::Linear)
            c["DepthQuantization"] = "Linear";
        if (!entry.color_file.empty()) c["NameColor"] = entry.color_file;
        if (!entry.depth_file.empty()) c["NameDepth"] = entry.depth_file;
        // RVS and TMIV require both, for image files too.
        c["ColorSpace"] = "YUV420";
        c["DepthColorSpace"] = entry.depth_chroma == ChromaFormat::Yuv400 ? "YUV400" : "YUV420";
        if (entry.yuv.matrix != YuvMatrix::Bt709) c["YuvMatrix"] = "BT601";
        if (entry.yuv.range != YuvRange::Limited) c["YuvRange"] = "Full";
        cameras.push_back(std::move(c));
    }
    json root;
    root["Version"] = "4.0";
    root["Content_name"] = list.content_name;
    root["Fps"] = 30;
    root["Frames_number"] = list.frames;
    root["cameras"] = std::move(cameras);
    return root.dump(1) + "\n";
}

void writeCameraList(const fs::path& file, const CameraList& list) {
    writeTextAtomically(file, cameraListText(list));
}

}  // namespace odibr
