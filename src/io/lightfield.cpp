#include "odibr/lightfield.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>

#include "odibr/error.h"
#include "odibr/image_io.h"
#include "odibr/interrupt.h"
#include "odibr/yuv.h"

namespace odibr {

namespace fs = std::filesystem;

namespace {

std::string sizeText(int width, int height) {
    return std::to_string(width) + "x" + std::to_string(height);
}

// What a camera's colour or depth file is, for error messages.
std::string fieldOf(const CameraEntry& entry, const char* what) {
    return "camera '" + entry.camera.name + "' " + what;
}

// The channel layouts a colour or depth file may have.
struct ChannelRule {
    int max_channels;
    const char* reason;
};
constexpr ChannelRule kColourChannels{
    4, "expected 1 (grey), 2 (grey + alpha), 3 (RGB) or 4 (RGBA) channels"};
// Depth has one channel; a grey RGB file is refused too, as it is most often a colour image
// named as depth.
constexpr ChannelRule kDepthChannels{
    2, "expected 1 (grey) or 2 (grey + alpha) channels: a depth map is not a colour image"};

// The header checks shared by colour and depth, made before any pixel is decoded: the size the
// camera declares, a channel layout of `rule` and, for integer files, at least the declared bits
// per sample.
ImageHeaderCheck headerCheck(const fs::path& file, const CameraEntry& entry, const char* what,
                             ChannelRule rule, int declared_bits, const char* bits_key) {
    return [&file, &entry, what, rule, declared_bits, bits_key](const ImageHeader& header) {
        const Camera& camera = entry.camera;
        if (header.width != camera.width || header.height != camera.height) {
            throw Error(file.string(), fieldOf(entry, what) + " size",
                        sizeText(header.width, header.height),
                        "the camera declares Resolution " + sizeText(camera.width, camera.height));
        }
        if (header.channels > rule.max_channels) {
            throw Error(file.string(), fieldOf(entry, what) + " channels",
                        std::to_string(header.channels), rule.reason);
        }
        if (!header.is_float && header.bits < declared_bits) {
            throw Error(file.string(), "camera '" + camera.name + "' " + bits_key,
                        std::to_string(declared_bits),
                        "the file has only " + std::to_string(header.bits) + " bits per sample");
        }
    };
}

// Integer samples of `stored` as levels of a `declared_bits` code (values in a wider container
// use its low bits, as MPEG tools write 10-bit data into 16-bit files): the first `used`
// channels of every pixel, in order.
std::vector<std::uint32_t> levelsOf(const fs::path& file, const StoredImage& stored,
                                    const CameraEntry& entry, int declared_bits,
                                    const char* bits_key, int used) {
    const Image& in = stored.image;
    const double file_max = double((std::uint64_t(1) << stored.bits) - 1);
    const std::uint32_t declared_max = std::uint32_t((std::uint64_t(1) << declared_bits) - 1);
    std::vector<std::uint32_t> levels(in.pixelCount() * std::size_t(used));
    for (std::size_t p = 0; p < in.pixelCount(); ++p) {
        for (int c = 0; c < used; ++c) {
            // Samples are codes over the file's maximum, so never negative: rounding half up
            // is std::lround's result without its library call.
            const auto level = std::uint32_t(in.pixels[p * in.channels + c] * file_max + 0.5);
            if (level > declared_max) {
                throw Error(file.string(), "camera '" + entry.camera.name + "' " + bits_key,
                            std::to_string(declared_bits),
                            "sample value " + std::to_string(level) + " at pixel " +
                                std::to_string(p % in.width) + "," + std::to_string(p / in.width) +
                                " exceeds the declared bit depth");
            }
            levels[p * used + c] = level;
        }
    }
    return levels;
}

// The linear value of every sRGB code of a bit depth, made once per process (loads run in
// parallel): the values srgbToLinear gives per sample, without a pow per sample.
const std::vector<float>& srgbDecodeTable(int bits) {
    static std::array<std::once_flag, 17> made;
    static std::array<std::vector<float>, 17> tables;
    std::call_once(made[bits], [bits] {
        const float scale = 1.0f / float((1u << bits) - 1);
        std::vector<float>& table = tables[bits];
        table.resize(std::size_t(1) << bits);
        for (std::size_t code = 0; code < table.size(); ++code) {
            table[code] = srgbToLinear(float(code) * scale);
        }
    });
    return tables[bits];
}

fs::path firstExisting(const fs::path& dir, const std::vector<std::string>& candidates) {
    for (const auto& name : candidates) {
        if (fs::exists(dir / name)) return dir / name;
    }
    return dir / candidates.front();
}

}  // namespace

std::vector<Camera> LightField::cameras() const {
    std::vector<Camera> out;
    out.reserve(views.size());
    for (const View& v : views) out.push_back(v.camera());
    return out;
}

fs::path cameraFileOf(const fs::path& dir_or_file) {
    if (fs::is_directory(dir_or_file)) return dir_or_file / "cameras.json";
    return dir_or_file;
}

std::string frameFileName(const std::string& pattern, std::size_t frame) {
    const std::size_t at = pattern.find('%');
    if (at == std::string::npos) return pattern;
    std::size_t end = at + 1;
    int width = 0;
    if (end < pattern.size() && pattern[end] == '0') ++end;
    if (end < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[end]))) {
        width = pattern[end++] - '0';
    }
    if (end >= pattern.size() || pattern[end] != 'd' ||
        pattern.find('%', end) != std::string::npos) {
        throw Error(pattern, "frame pattern", pattern, "expected one %d or %0Nd");
    }
    std::string number = std::to_string(frame);
    if (int(number.size()) < width) number.insert(0, std::size_t(width) - number.size(), '0');
    return pattern.substr(0, at) + number + pattern.substr(end + 1);
}

void checkCameraFileName(const fs::path& dir, const std::string& name) {
    if (name.empty() || fs::path(name).has_parent_path() || name == "." || name == ".." ||
        name.find('\\') != std::string::npos) {
        throw Error(dir.string(), "camera name", name, "not a plain file name");
    }
    if (name.find('%') != std::string::npos) {
        throw Error(dir.string(), "camera name", name,
                    "'%' would read as a frame pattern in its file names");
    }
}

fs::path colorFileOf(const fs::path& dir, const CameraEntry& entry, std::size_t frame) {
    if (!entry.color_file.empty()) return dir / frameFileName(entry.color_file, frame);
    const std::string& n = entry.camera.name;
    return firstExisting(dir, {n + "_color.png", n + ".png"});
}

fs::path depthFileOf(const fs::path& dir, const CameraEntry& entry, std::size_t frame) {
    if (!entry.depth_file.empty()) return dir / frameFileName(entry.depth_file, frame);
    const std::string& n = entry.camera.name;
    return firstExisting(dir, {n + "_depth.exr", n + "_depth16.png", n + "_depth.png"});
}

Image loadColor(const fs::path& file, const CameraEntry& entry, std::size_t frame) {
    const int bits = entry.bit_depth_color;
    if (isYuvFile(file)) {
        const YuvFormat format{entry.camera.width, entry.camera.height, bits, entry.color_chroma};
        // Values beyond [0, 1] (a 4:2:0 decode leaves the gamut beside colour edges) are kept,
        // so that converting the light field back gives the same codes.
        Image rgb = yuvToRgb(readYuvFrame(file, format, frame), entry.yuv);
        for (float& v : rgb.pixels) v = srgbToLinear(v);
        return rgb;
    }
    const StoredImage stored =
        readImageFile(file, fieldOf(entry, "colour"),
                      headerCheck(file, entry, "colour", kColourChannels, bits, "BitDepthColor"));
    const Image& in = stored.image;
    const int used = in.channels <= 2 ? 1 : 3;  // alpha is ignored; grey fills R, G and B
    Image rgb(in.width, in.height, 3);
    if (!stored.is_float) {
        // Rescale from the declared code to [0, 1], then decode sRGB (finite by construction).
        const auto levels = levelsOf(file, stored, entry, bits, "BitDepthColor", used);
        const std::vector<float>& linear = srgbDecodeTable(bits);
        for (std::size_t p = 0; p < in.pixelCount(); ++p) {
            for (int c = 0; c < 3; ++c) {
                rgb.pixels[p * 3 + c] = linear[levels[p * used + (used == 1 ? 0 : c)]];
            }
        }
        return rgb;
    }
    for (std::size_t p = 0; p < in.pixelCount(); ++p) {
        for (int c = 0; c < 3; ++c) {
            const float v = in.pixels[p * in.channels + (used == 1 ? 0 : c)];
            if (!std::isfinite(v)) {
                throw Error(file.string(),
                            fieldOf(entry, "colour") + " pixel " + std::to_string(p % in.width) +
                                "," + std::to_string(p / in.width),
                            std::to_string(v), "colour is not a finite number");
            }
            rgb.pixels[p * 3 + c] = v;
        }
    }
    return rgb;
}

Image loadDepth(const fs::path& file, const CameraEntry& entry, std::size_t& invalid_count,
                std::size_t frame) {
    const int bits = entry.bit_depth_depth;
    if (isYuvFile(file)) {
        const Camera& cam = entry.camera;
        const YuvFormat format{cam.width, cam.height, bits, entry.depth_chroma};
        Image depth = depthFromYuv(readYuvFrame(file, format, frame), cam.depth_near, cam.depth_far,
                                   entry.has_invalid_depth, entry.depth_quantization);
        invalid_count = 0;
        for (float& z : depth.pixels) {
            if (!isValidDepth(z)) z = 0, ++invalid_count;
        }
        return depth;
    }
    const StoredImage stored =
        readImageFile(file, fieldOf(entry, "depth"),
                      headerCheck(file, entry, "depth", kDepthChannels, bits, "BitDepthDepth"));
    const Image& in = stored.image;
    const Camera& cam = entry.camera;
    if (in.channels == 2) {
        // A second channel is accepted only as an opaque alpha, which carries nothing.
        for (std::size_t p = 0; p < in.pixelCount(); ++p) {
            if (in.pixels[p * 2 + 1] != 1.0f) {
                throw Error(file.string(), fieldOf(entry, "depth") + " channels", "2",
                            "expected a single-channel depth map (pixel " +
                                std::to_string(p % in.width) + "," + std::to_string(p / in.width) +
                                " is not opaque)");
            }
        }
    }

    Image depth(in.width, in.height, 1);
    invalid_count = 0;
    std::vector<std::uint32_t> levels;
    if (!stored.is_float) levels = levelsOf(file, stored, entry, bits, "BitDepthDepth", 1);
    for (int y = 0; y < in.height; ++y) {
        for (int x = 0; x < in.width; ++x) {
            const std::size_t p = std::size_t(y) * in.width + x;
            double z;
            if (stored.is_float) {
                z = in.pixels[p * in.channels];
                if (entry.depth_is_distance && cam.projection == Projection::Perspective) {
                    z /= cam.directionCamera({x + 0.5, y + 0.5}).norm();
                }
            } else {
                const std::uint32_t level = levels[p];
                z = (entry.has_invalid_depth && level == 0)
                        ? 0.0
                        : dequantizeDepth(level, bits, cam.depth_near, cam.depth_far,
                                          entry.depth_quantization);
            }
            if (!isValidDepth(float(z))) {
                ++invalid_count;
                z = 0;
            }
            depth.at(x, y) = float(z);
        }
    }
    return depth;
}

CameraList readLightFieldCameras(const fs::path& dir_or_file,
                                 const std::vector<std::string>& only) {
    const fs::path camera_file = cameraFileOf(dir_or_file);
    CameraList list = readCameraList(camera_file);
    std::string unknown;
    list.cameras = camerasNamed(std::move(list.cameras), only, unknown);
    if (!unknown.empty()) {
        throw Error(camera_file.string(), "camera", unknown, "no camera of that name");
    }
    return list;
}

LightField loadLightField(const fs::path& dir_or_file, const std::vector<std::string>& only,
                          std::size_t frame) {
    const fs::path camera_file = cameraFileOf(dir_or_file);
    const CameraList list = readLightFieldCameras(camera_file, only);
    LightField lf;
    lf.dir = camera_file.parent_path();
    lf.content_name = list.content_name;

    // Raw video files count their own frames (readYuvFrame checks); image sequences and stills
    // hold Frames_number.
    if (!isYuvFile(list.cameras.front().color_file) && frame >= std::size_t(list.frames)) {
        throw Error(camera_file.string(), "frame", std::to_string(frame),
                    "the light field has " + std::to_string(list.frames) + " frames");
    }
    lf.views.resize(list.cameras.size());
    std::vector<std::exception_ptr> errors(list.cameras.size());
    tbb::parallel_for(std::size_t(0), list.cameras.size(), [&](std::size_t i) {
        try {
            throwIfInterrupted();
            View& v = lf.views[i];
            v.entry = list.cameras[i];
            // An image sequence names a file per frame; a video file holds them all.
            v.color = loadColor(colorFileOf(lf.dir, v.entry, frame), v.entry, frame);
            v.depth =
                loadDepth(depthFileOf(lf.dir, v.entry, frame), v.entry, v.invalid_depth, frame);
        } catch (...) {
            errors[i] = std::current_exception();
        }
    });
    // Report the first failing camera in file order, whatever the thread schedule.
    for (const auto& e : errors) {
        if (e) std::rethrow_exception(e);
    }
    return lf;
}

Vec3d rigCentre(const std::vector<Camera>& cameras) {
    // Summed in a fixed order of the positions, so that the centre (and everything rebased on
    // it) is bit for bit the same whatever the order of the cameras.
    std::vector<Vec3d> positions;
    for (const Camera& c : cameras) positions.push_back(c.C);
    std::sort(positions.begin(), positions.end(), [](const Vec3d& a, const Vec3d& b) {
        return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
    });
    Vec3d sum = Vec3d::Zero();
    for (const Vec3d& p : positions) sum += p;
    return cameras.empty() ? sum : Vec3d(sum / double(cameras.size()));
}

double medianNeighbourSpacing(const std::vector<Camera>& cameras) {
    if (cameras.size() < 2) return 0.0;
    std::vector<double> nearest(cameras.size(), std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < cameras.size(); ++i) {
        for (std::size_t j = 0; j < cameras.size(); ++j) {
            const double d = (cameras[i].C - cameras[j].C).norm();
            // Coincident cameras (the same pose twice) say nothing about the rig's spacing.
            if (i != j && d > 0) nearest[i] = std::min(nearest[i], d);
        }
    }
    nearest.erase(
        std::remove(nearest.begin(), nearest.end(), std::numeric_limits<double>::infinity()),
        nearest.end());
    if (nearest.empty()) return 0.0;
    std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 2, nearest.end());
    return nearest[nearest.size() / 2];
}

}  // namespace odibr
