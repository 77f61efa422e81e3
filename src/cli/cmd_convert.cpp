// odibr convert SRC --to yuv|png|exr --out DIR [--frames START:COUNT]: a light field (video or
// still) rewritten with its colour and depth in another format, cameras.json to match.

#include <algorithm>
#include <cstdio>
#include <memory>
#include <utility>

#include "commands.h"
#include "nerf_import.h"
#include "odibr/atomic_file.h"
#include "odibr/camera_json.h"
#include "odibr/error.h"
#include "odibr/image_io.h"
#include "odibr/lightfield.h"
#include "odibr/yuv.h"
#include "options.h"

namespace odibr::cli {

namespace fs = std::filesystem;

namespace {

enum class Target { Yuv, Png, Exr };

struct ConvertArgs {
    std::string source, to, out, frames;
    int color_bits = 0;  // YUV colour bit depth; 0 = the source's BitDepthColor
    InputFaults faults;  // put into the converted inputs
};

// sRGB encoding that keeps negative values (on the linear segment) instead of clipping them.
Image encoded(const Image& linear) {
    Image out = linear;
    for (float& v : out.pixels) v = v < 0 ? 12.92f * v : linearToSrgb(v);
    return out;
}

// The depth map as integer codes at `bits` in [0, 1] values of a 16-bit PNG; 0 = invalid.
Image depthCodes(const Image& depth, const CameraEntry& entry, int bits, bool has_invalid_depth) {
    Image codes(depth.width, depth.height, 1);
    const Camera& cam = entry.camera;
    for (std::size_t p = 0; p < depth.pixels.size(); ++p) {
        const std::uint32_t code = depthCode(depth.pixels[p], bits, cam.depth_near, cam.depth_far,
                                             entry.depth_quantization, has_invalid_depth);
        codes.pixels[p] = float(code) / 65535.0f;
    }
    return codes;
}

// Whether some frame of the range has a pixel without depth (which code 0 must then stand for
// in integer files).
bool anyInvalidDepth(const fs::path& dir, const CameraEntry& source, FrameRange range) {
    if (source.has_invalid_depth) return true;
    for (std::size_t k = 0; k < range.count; ++k) {
        const std::size_t frame = range.start + k;
        std::size_t invalid = 0;
        (void)loadDepth(depthFileOf(dir, source, frame), source, invalid, frame);
        if (invalid > 0) return true;
    }
    return false;
}

// One camera's frames, converted; returns its entry in the new cameras.json.
CameraEntry convertCamera(const fs::path& dir, const CameraEntry& source, std::size_t index,
                          FrameRange range, Target target, int color_bits,
                          const InputFaults& faults, const fs::path& out) {
    const Camera& cam = source.camera;
    CameraEntry entry = source;
    entry.has_invalid_depth = anyInvalidDepth(dir, source, range);
    std::vector<YuvFrame> colour_frames, depth_frames;
    const bool sequence = range.count > 1;
    for (std::size_t k = 0; k < range.count; ++k) {
        const std::size_t frame = range.start + k;
        View view;
        view.entry = source;
        view.color = loadColor(colorFileOf(dir, source, frame), source, frame);
        view.depth = loadDepth(depthFileOf(dir, source, frame), source, view.invalid_depth, frame);
        applyInputFaults(view, index, frame, faults);
        const Image& colour = view.color;
        const Image& depth = view.depth;
        if (target == Target::Yuv) {
            colour_frames.push_back(rgbToYuv(encoded(colour), color_bits, source.yuv));
            depth_frames.push_back(depthToYuv(depth, source.bit_depth_depth, source.depth_chroma,
                                              cam.depth_near, cam.depth_far,
                                              entry.has_invalid_depth, source.depth_quantization));
            continue;
        }
        const std::string suffix = sequence ? "_" + frameFileName("%04d", k) : std::string();
        if (target == Target::Png) {
            writeImageFile(out / (cam.name + "_color" + suffix + ".png"), encoded(colour),
                           SampleType::Uint16);
            writeImageFile(
                out / (cam.name + "_depth" + suffix + ".png"),
                depthCodes(depth, source, source.bit_depth_depth, entry.has_invalid_depth),
                SampleType::Uint16);
        } else {
            writeImageFile(out / (cam.name + "_color" + suffix + ".exr"), colour,
                           SampleType::Float);
            writeImageFile(out / (cam.name + "_depth" + suffix + ".exr"), depth, SampleType::Float);
        }
    }
    const std::string pattern = sequence ? "_%04d" : "";
    switch (target) {
        case Target::Yuv: {
            entry.color_file = yuvFileName(
                cam.name + "_texture", {cam.width, cam.height, color_bits, ChromaFormat::Yuv420});
            entry.bit_depth_color = color_bits;
            entry.depth_file =
                yuvFileName(cam.name + "_depth",
                            {cam.width, cam.height, source.bit_depth_depth, source.depth_chroma});
            writeYuvFile(out / entry.color_file, colour_frames);
            writeYuvFile(out / entry.depth_file, depth_frames);
            break;
        }
        case Target::Png:
            entry.color_file = cam.name + "_color" + pattern + ".png";
            entry.depth_file = cam.name + "_depth" + pattern + ".png";
            entry.bit_depth_color = 16;
            break;
        case Target::Exr:
            entry.color_file = cam.name + "_color" + pattern + ".exr";
            entry.depth_file = cam.name + "_depth" + pattern + ".exr";
            break;
    }
    // Depth is loaded as planar z for perspective cameras, distance for equirectangular ones.
    entry.depth_is_distance = cam.projection == Projection::Equirectangular;
    return entry;
}

int runConvert(const ConvertArgs& args) {
    if (const auto transforms = transformsFileOf(args.source)) {
        if (!args.to.empty() || !args.frames.empty()) {
            throw Error(transforms->string(), "--to", args.to,
                        "a NeRF transforms file is imported as it is");
        }
        const std::size_t cameras = importTransforms(*transforms, args.out);
        std::printf("%zu cameras imported from %s -> %s\n", cameras, transforms->c_str(),
                    (fs::path(args.out) / "cameras.json").c_str());
        return 0;
    }
    if (args.to.empty()) throw Error("", "--to", "", "expected yuv, png or exr");
    validate(args.faults);
    const Target target = args.to == "yuv"   ? Target::Yuv
                          : args.to == "png" ? Target::Png
                                             : Target::Exr;
    const fs::path camera_file = cameraFileOf(args.source);
    const CameraList list = readCameraList(camera_file);
    const fs::path dir = camera_file.parent_path();
    const FrameRange range = parseFrameRange(args.frames, framesOfLightField(camera_file));
    const fs::path out(args.out);
    if (fs::exists(out) && !fs::is_directory(out)) {
        throw Error(out.string(), "--out", out.string(), "exists and is not a folder");
    }
    if (fs::exists(out / "cameras.json") && fs::equivalent(out / "cameras.json", camera_file)) {
        throw Error(out.string(), "--out", out.string(), "is the source light field's folder");
    }
    // Every video file must hold the frames asked for, before anything is written.
    for (const CameraEntry& e : list.cameras) {
        const Camera& c = e.camera;
        const std::pair<std::string, YuvFormat> files[] = {
            {e.color_file, {c.width, c.height, e.bit_depth_color, e.color_chroma}},
            {e.depth_file, {c.width, c.height, e.bit_depth_depth, e.depth_chroma}}};
        for (const auto& [name, format] : files) {
            if (!isYuvFile(name)) continue;
            const std::size_t held = yuvFrameCount(dir / name, format);
            if (held < range.start + range.count) {
                throw Error(
                    (dir / name).string(), "frames", std::to_string(held),
                    "fewer than the " + std::to_string(range.start + range.count) + " asked for");
            }
        }
    }
    fs::create_directories(out);
    CameraList converted = list;
    converted.frames = int(range.count);
    for (std::size_t i = 0; i < list.cameras.size(); ++i) {
        const int bits = args.color_bits ? args.color_bits : list.cameras[i].bit_depth_color;
        converted.cameras[i] =
            convertCamera(dir, list.cameras[i], i, range, target, bits, args.faults, out);
        std::printf("%s: %zu frames\n", list.cameras[i].camera.name.c_str(), range.count);
    }
    // Last, so that a folder without cameras.json is visibly incomplete.
    if (args.faults.any()) {
        writeTextAtomically(out / kInputFaultsFile, inputFaultsJson(args.faults));
    }
    writeCameraList(out / "cameras.json", converted);
    return 0;
}

}  // namespace

Subcommand addConvert(CLI::App& app) {
    auto* sub = app.add_subcommand(
        "convert",
        "Rewrite a light field's colour and depth as YUV video, PNG or EXR, or import a NeRF "
        "transforms.json");
    auto args = std::make_shared<ConvertArgs>();
    sub->add_option("SRC", args->source,
                    "Light field folder (or its cameras.json), or a transforms.json to import")
        ->required();
    sub->add_option("--to", args->to,
                    "yuv (raw planar video files), png (16-bit colour and depth codes) or exr "
                    "(float linear colour, depth in metres)")
        ->check(CLI::IsMember({"yuv", "png", "exr"}));
    sub->add_option("--out", args->out, "Output folder")->required();
    sub->add_option("--frames", args->frames, "START:COUNT (default: every frame)");
    addInputFaultOptions(*sub, args->faults);
    sub->add_option("--color-bits", args->color_bits,
                    "YUV colour bit depth (default: the source's BitDepthColor; 16 after --to png)")
        ->check(CLI::Range(8, 16));
    return {sub, [args]() { return runConvert(*args); }};
}

}  // namespace odibr::cli
