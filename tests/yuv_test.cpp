// Raw planar YUV video: lossless round trips of colour and depth, frames read by offset, files
// of the wrong size refused with the sizes named, and a light field of .yuv files that loads
// and renders as its still-image original does.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "odibr/camera_convert.h"
#include "odibr/camera_json.h"
#include "odibr/error.h"
#include "odibr/image_io.h"
#include "odibr/lightfield.h"
#include "odibr/metrics.h"
#include "odibr/rig.h"
#include "odibr/synth.h"
#include "odibr/yuv.h"
#include "test_support.h"

namespace odibr {
namespace {

namespace fs = std::filesystem;
using namespace test;

// Smooth, saturated R'G'B' inside [0.05, 0.95], different per frame; odd sizes exercise the
// rounded-up chroma planes. With `block` > 1 each block × block square is one colour.
Image testColours(int w, int h, int frame, int block = 1) {
    Image rgb(w, h, 3);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            for (int c = 0; c < 3; ++c) {
                const double phase =
                    0.37 * (x / block) + 0.23 * (y / block) + 1.7 * c + 0.9 * frame;
                rgb.at(x, y, c) = float(0.5 + 0.45 * std::sin(phase));
            }
        }
    }
    return rgb;
}

TEST(Yuv, ColourRoundTripsAreLosslessAtTheSameBitDepth) {
    const ScratchDir dir("yuv-colour");
    for (const int bits : {8, 10}) {
        for (const YuvMatrix matrix : {YuvMatrix::Bt709, YuvMatrix::Bt601}) {
            for (const YuvRange range : {YuvRange::Limited, YuvRange::Full}) {
                const YuvColour colour{matrix, range};
                std::vector<YuvFrame> frames;
                for (int f = 0; f < 3; ++f)
                    frames.push_back(rgbToYuv(testColours(37, 23, f), bits, colour));
                const fs::path file = dir / ("c" + std::to_string(bits) + ".yuv");
                writeYuvFile(file, frames);
                const YuvFormat format{37, 23, bits, ChromaFormat::Yuv420};
                ASSERT_EQ(yuvFrameCount(file, format), 3u);
                // Frame 1 by offset, to R'G'B', through a float EXR and back to the same codes.
                const YuvFrame read = readYuvFrame(file, format, 1);
                EXPECT_EQ(read.y, frames[1].y);
                EXPECT_EQ(read.u, frames[1].u);
                EXPECT_EQ(read.v, frames[1].v);
                const fs::path exr = dir / "frame.exr";
                writeImageFile(exr, yuvToRgb(read, colour), SampleType::Float);
                const YuvFrame back = rgbToYuv(readImageFile(exr).image, bits, colour);
                EXPECT_EQ(back.y, read.y) << bits << " bits";
                EXPECT_EQ(back.u, read.u) << bits << " bits";
                EXPECT_EQ(back.v, read.v) << bits << " bits";
            }
        }
    }
}

TEST(Yuv, DepthRoundTripsAreLosslessIn400And420) {
    const ScratchDir dir("yuv-depth");
    Image depth(40, 30, 1);
    for (int y = 0; y < 30; ++y) {
        for (int x = 0; x < 40; ++x) depth.at(x, y) = float(0.6 + 0.05 * x + 0.2 * y);
    }
    depth.at(3, 4) = 0;  // invalid: code 0
    for (const ChromaFormat chroma : {ChromaFormat::Yuv400, ChromaFormat::Yuv420}) {
        const YuvFrame frame = depthToYuv(depth, 16, chroma, 0.5, 10, true);
        const fs::path file = dir / "depth.yuv";
        writeYuvFile(file, {frame, frame});
        const YuvFormat format{40, 30, 16, chroma};
        EXPECT_EQ(fs::file_size(file), 2 * format.frameBytes());
        const YuvFrame read = readYuvFrame(file, format, 1);
        EXPECT_EQ(read.y, frame.y);
        const Image metres = depthFromYuv(read, 0.5, 10, true);
        EXPECT_EQ(metres.at(3, 4), 0.0f);
        EXPECT_EQ(depthToYuv(metres, 16, chroma, 0.5, 10, true).y, frame.y);
        // Within half a 16-bit step of inverse depth.
        const double step = (1 / 0.5 - 1 / 10.0) / 65535;
        EXPECT_NEAR(1 / metres.at(20, 10), 1 / depth.at(20, 10), 0.5 * step + 1e-9);
    }
}

TEST(Yuv, FilesOfTheWrongSizeAreRefusedWithTheSizes) {
    const ScratchDir dir("yuv-size");
    const YuvFormat format{16, 8, 10, ChromaFormat::Yuv420};
    const std::size_t frame = format.frameBytes();
    EXPECT_EQ(frame, (16 * 8 + 2 * 8 * 4) * 2u);
    for (const std::size_t size : {2 * frame - 1, 2 * frame + 3, std::size_t(0)}) {
        const fs::path file = dir / ("v" + std::to_string(size) + ".yuv");
        std::ofstream(file, std::ios::binary) << std::string(size, '\0');
        try {
            (void)readYuvFrame(file, format, 0);
            ADD_FAILURE() << "accepted " << size << " bytes";
        } catch (const Error& e) {
            EXPECT_EQ(e.file(), file.string());
            EXPECT_EQ(e.value(), std::to_string(size) + " bytes");
            EXPECT_NE(std::string(e.what()).find(std::to_string(frame) + " bytes each"),
                      std::string::npos)
                << e.what();
        }
    }
    // A frame past the end, and a code above the bit depth, are named too.
    const fs::path two = dir / "two.yuv";
    std::ofstream(two, std::ios::binary) << std::string(2 * frame, '\0');
    EXPECT_THROW((void)readYuvFrame(two, format, 2), Error);
    const fs::path high = dir / "high.yuv";
    std::ofstream(high, std::ios::binary) << std::string(frame, '\xff');
    EXPECT_THROW((void)readYuvFrame(high, format, 0), Error);
}

// A light field in memory and the same as 10-bit 4:2:0 colour with 16-bit 4:0:0 depth videos
// of two frames (the second the scene, the first another): loaded at frame 1 it holds the
// 4:2:0 colour exactly and the depth within half a step, and a view rendered from it matches
// the one from the in-memory light field with the same 4:2:0 colour.
TEST(Yuv, VideoLightFieldLoadsAndRendersAsItsStills) {
    SynthScene scene = makeScene("room");
    CameraSettings settings;
    settings.width = settings.height = 64;
    settings.fov_deg = 90;
    settings.depth_near = 0.5, settings.depth_far = 20;
    const std::vector<Camera> rig = makeRig(parseRigSpec("icosphere:1:0.2"), settings);
    LightField stills = synthLightField(scene, rig, 2);
    const ScratchDir dir("yuv-lf");
    CameraList list;
    for (View& v : stills.views) {
        CameraEntry e = v.entry;
        const std::string& name = e.camera.name;
        e.color_file = name + "_texture_64x64_yuv420p10le.yuv";
        e.depth_file = name + "_depth_64x64_yuv400p16le.yuv";
        e.bit_depth_color = 10;
        e.bit_depth_depth = 16;
        e.depth_chroma = ChromaFormat::Yuv400;
        e.has_invalid_depth = true;
        const YuvFrame colour = rgbToYuv(srgbEncoded(v.color), 10, e.yuv);
        // What 4:2:0 keeps of the colour, as loadColor decodes it.
        Image kept = yuvToRgb(colour, e.yuv);
        for (float& c : kept.pixels) c = srgbToLinear(c);
        v.color = kept;
        const YuvFrame other = rgbToYuv(testColours(64, 64, 0), 10, e.yuv);
        writeYuvFile(dir / e.color_file, {other, colour});
        const YuvFrame depth = depthToYuv(v.depth, 16, ChromaFormat::Yuv400, e.camera.depth_near,
                                          e.camera.depth_far, true);
        writeYuvFile(dir / e.depth_file, {depth, depth});
        list.cameras.push_back(e);
    }
    writeCameraList(dir / "cameras.json", list);
    const CameraList reread = readCameraList(dir / "cameras.json");
    EXPECT_EQ(reread.cameras.front().depth_chroma, ChromaFormat::Yuv400);

    const LightField video = loadLightField(dir.path(), {}, 1);
    ASSERT_EQ(video.views.size(), stills.views.size());
    for (std::size_t i = 0; i < video.views.size(); ++i) {
        EXPECT_EQ(video.views[i].color.pixels, stills.views[i].color.pixels)
            << video.views[i].camera().name;
        for (std::size_t p = 0; p < video.views[i].depth.pixels.size(); ++p) {
            const float a = video.views[i].depth.pixels[p], b = stills.views[i].depth.pixels[p];
            ASSERT_NEAR(a, b, 1.6e-5 * b * b + 1e-6) << p;  // half a 16-bit inverse-depth step
        }
    }
    Camera view = rig.front();
    view.name = "between";
    view.C = 0.5 * (rig[0].C + rig[1].C);
    const Film from_stills = rendererFor("ray", stills, BlendSettings{}, {view})->render(view);
    const Film from_video = rendererFor("ray", video, BlendSettings{}, {view})->render(view);
    EXPECT_GE(psnr8(srgbEncoded(from_video.rgb), srgbEncoded(from_stills.rgb)), 45.0);
    EXPECT_EQ(from_video.holes, from_stills.holes);
}

// A video light field of three frames (or one frame three times, when not `moving`), 8- or 10-bit
// 4:2:0 colour and 16-bit depth (4:0:0 or 4:2:0). With `block` 2 every pixel's colour is its chroma
// sample's, so that its R'G'B' stays inside [0, 1], as PNG must store it; with 1 some pixels beside
// colour edges leave the gamut.
void writeVideoLightField(const fs::path& dir, int colour_bits, ChromaFormat depth_chroma,
                          int block, bool moving = true) {
    fs::create_directories(dir);
    CameraSettings settings;
    settings.width = 24, settings.height = 18;
    settings.depth_near = 0.5, settings.depth_far = 20;
    CameraList list;
    list.frames = 3;
    for (const Camera& cam : makeRig(parseRigSpec("plane:2:1:0.1"), settings)) {
        CameraEntry e;
        e.camera = cam;
        e.color_file = cam.name + "_texture.yuv";
        e.depth_file = cam.name + "_depth.yuv";
        e.bit_depth_color = colour_bits;
        e.depth_chroma = depth_chroma;
        e.has_invalid_depth = true;
        std::vector<YuvFrame> colour, depth;
        for (int frame = 0; frame < 3; ++frame) {
            const int f = moving ? frame : 0;
            colour.push_back(
                rgbToYuv(testColours(24, 18, f + int(cam.C.y() * 10), block), colour_bits, e.yuv));
            Image z(24, 18, 1);
            for (int p = 0; p < 24 * 18; ++p) z.pixels[p] = float(1 + 0.01 * p + 0.5 * f);
            z.pixels[5] = 0;
            depth.push_back(depthToYuv(z, 16, depth_chroma, 0.5, 20, true));
        }
        writeYuvFile(dir / e.color_file, colour);
        writeYuvFile(dir / e.depth_file, depth);
        list.cameras.push_back(e);
    }
    writeCameraList(dir / "cameras.json", list);
}

// Frames in the first camera's YUV colour file.
std::size_t framesOfVideo(const fs::path& dir) {
    const CameraEntry e = readCameraList(dir / "cameras.json").cameras.front();
    return yuvFrameCount(dir / e.color_file, {e.camera.width, e.camera.height, e.bit_depth_color,
                                              ChromaFormat::Yuv420});
}

std::string bytesOf(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

// YUV → PNG → YUV (colours inside the gamut) and YUV → EXR → YUV (any colours) give the same
// files byte for byte; a frame range keeps exactly those frames; a range past the end is
// refused before anything is written.
TEST(YuvConvert, RoundTripsThroughPngAndExrAreLossless) {
    for (const auto& [bits, chroma, block] :
         {std::tuple{8, ChromaFormat::Yuv400, 2}, std::tuple{10, ChromaFormat::Yuv420, 2},
          std::tuple{10, ChromaFormat::Yuv420, 1}}) {
        const ScratchDir dir("yuv-convert");
        writeVideoLightField(dir / "src", bits, chroma, block);
        const CameraList source = readCameraList(dir / "src" / "cameras.json");
        // PNG clips R'G'B' to [0, 1]: lossless where the colours stay inside; EXR always.
        const std::vector<const char*> stills =
            block == 2 ? std::vector<const char*>{"png", "exr"} : std::vector<const char*>{"exr"};
        for (const char* still : stills) {
            const fs::path still_dir = dir / still, back = dir / (std::string(still) + "-yuv");
            const auto to_still = runOdibr("convert " + (dir / "src").string() + " --to " + still +
                                           " --out " + still_dir.string());
            ASSERT_EQ(to_still.exit_code, 0) << to_still.err;
            EXPECT_EQ(readCameraList(still_dir / "cameras.json").frames, 3);
            const auto to_yuv =
                runOdibr("convert " + still_dir.string() + " --to yuv --color-bits " +
                         std::to_string(bits) + " --out " + back.string());
            ASSERT_EQ(to_yuv.exit_code, 0) << to_yuv.err;
            const CameraList converted = readCameraList(back / "cameras.json");
            for (std::size_t i = 0; i < source.cameras.size(); ++i) {
                EXPECT_EQ(bytesOf(back / converted.cameras[i].color_file),
                          bytesOf(dir / "src" / source.cameras[i].color_file))
                    << still << " " << bits << " bits";
                EXPECT_EQ(bytesOf(back / converted.cameras[i].depth_file),
                          bytesOf(dir / "src" / source.cameras[i].depth_file))
                    << still;
            }
        }
        // Frames 1 and 2 only: the last two frames of each file.
        const fs::path part = dir / "part";
        const auto ranged = runOdibr("convert " + (dir / "src").string() +
                                     " --to yuv --frames 1:2 --out " + part.string());
        ASSERT_EQ(ranged.exit_code, 0) << ranged.err;
        const CameraList kept = readCameraList(part / "cameras.json");
        EXPECT_EQ(kept.frames, 2);
        const std::string whole = bytesOf(dir / "src" / source.cameras[0].color_file);
        EXPECT_EQ(bytesOf(part / kept.cameras[0].color_file), whole.substr(whole.size() / 3));
        const auto past = runOdibr("convert " + (dir / "src").string() +
                                   " --to png --frames 2:2 --out " + (dir / "past").string());
        EXPECT_NE(past.exit_code, 0);
        EXPECT_NE(past.err.find("--frames"), std::string::npos) << past.err;
        EXPECT_NE(past.err.find("3 frames"), std::string::npos) << past.err;
        EXPECT_FALSE(fs::exists(dir / "past"));
    }
    // A truncated file of the last camera fails convert and render before either writes.
    const ScratchDir dir("yuv-truncated");
    writeVideoLightField(dir / "src", 10, ChromaFormat::Yuv420, 2);
    const CameraList source = readCameraList(dir / "src" / "cameras.json");
    const fs::path cut = dir / "src" / source.cameras.back().depth_file;
    fs::resize_file(cut, fs::file_size(cut) - 7);
    const auto convert =
        runOdibr("convert " + (dir / "src").string() + " --to png --out " + (dir / "png").string());
    EXPECT_NE(convert.exit_code, 0);
    EXPECT_NE(convert.err.find(cut.filename().string()), std::string::npos) << convert.err;
    EXPECT_NE(convert.err.find("bytes each"), std::string::npos) << convert.err;
    EXPECT_FALSE(fs::exists(dir / "png"));
    const auto render = runOdibr("render " + (dir / "src").string() + " --views " +
                                 (dir / "src" / "cameras.json").string() + " --frames 0:2 --out " +
                                 (dir / "render").string());
    EXPECT_NE(render.exit_code, 0);
    EXPECT_NE(render.err.find(cut.filename().string()), std::string::npos) << render.err;
    EXPECT_FALSE(fs::exists(dir / "render"));
}

// render --frames: a static sequence gives identical frames, and each frame of a moving one is
// the render of that frame alone as a still light field.
TEST(YuvRender, FramesRenderAsTheirStillsAndStaticOnesRepeat) {
    const ScratchDir dir("yuv-render");
    writeVideoLightField(dir / "static", 10, ChromaFormat::Yuv420, 1, false);
    const std::string views = (dir / "static" / "cameras.json").string();
    const auto still_run = runOdibr("render " + (dir / "static").string() + " --views " + views +
                                    " --frames 0:3 --out " + (dir / "static-out").string());
    ASSERT_EQ(still_run.exit_code, 0) << still_run.err;
    EXPECT_NE(still_run.out.find("frame 3/3"), std::string::npos) << still_run.out;
    EXPECT_NE(still_run.out.find("frames/min"), std::string::npos);
    const CameraList out = readCameraList(dir / "static-out" / "cameras.json");
    EXPECT_EQ(out.frames, 3);
    for (const CameraEntry& e : out.cameras) {
        const std::string first = bytesOf(dir / "static-out" / frameFileName(e.color_file, 0));
        EXPECT_FALSE(first.empty());
        for (std::size_t f = 1; f < 3; ++f) {
            EXPECT_EQ(bytesOf(dir / "static-out" / frameFileName(e.color_file, f)), first) << f;
            EXPECT_EQ(bytesOf(dir / "static-out" / frameFileName(e.depth_file, f)),
                      bytesOf(dir / "static-out" / frameFileName(e.depth_file, 0)));
        }
    }
    const auto report = nlohmann::json::parse(readText(dir / "static-out" / "report.json"));
    ASSERT_EQ(report["frames"].size(), 3u);
    EXPECT_EQ(report["frames"][2]["frame"], 2);
    // The output is itself a video light field of image sequences.
    EXPECT_EQ(loadLightField(dir / "static-out", {}, 2).views.size(), out.cameras.size());

    writeVideoLightField(dir / "moving", 10, ChromaFormat::Yuv420, 1, true);
    const auto moving = runOdibr("render " + (dir / "moving").string() + " --views " + views +
                                 " --frames 1:2 --out " + (dir / "moving-out").string());
    ASSERT_EQ(moving.exit_code, 0) << moving.err;
    const auto single = runOdibr("convert " + (dir / "moving").string() +
                                 " --to exr --frames 2:1 --out " + (dir / "frame2").string());
    ASSERT_EQ(single.exit_code, 0) << single.err;
    const auto alone = runOdibr("render " + (dir / "frame2").string() + " --views " + views +
                                " --out " + (dir / "frame2-out").string());
    ASSERT_EQ(alone.exit_code, 0) << alone.err;
    for (const CameraEntry& e : out.cameras) {
        // Output frame 1 of --frames 1:2 is input frame 2.
        EXPECT_EQ(bytesOf(dir / "moving-out" / (e.camera.name + "_f0001.png")),
                  bytesOf(dir / "frame2-out" / (e.camera.name + ".png")))
            << e.camera.name;
        EXPECT_NE(bytesOf(dir / "moving-out" / (e.camera.name + "_f0000.png")),
                  bytesOf(dir / "frame2-out" / (e.camera.name + ".png")));
    }

    // --out-format yuv: the same frames as raw video, read back as a video light field.
    const auto as_yuv =
        runOdibr("render " + (dir / "moving").string() + " --views " + views +
                 " --frames 1:2 --out-format yuv --out " + (dir / "moving-yuv").string());
    ASSERT_EQ(as_yuv.exit_code, 0) << as_yuv.err;
    const CameraList yuv_list = readCameraList(dir / "moving-yuv" / "cameras.json");
    EXPECT_EQ(yuv_list.frames, 2);
    EXPECT_EQ(yuv_list.cameras.front().color_file, "v000_texture_24x18_yuv420p10le.yuv");
    EXPECT_EQ(framesOfVideo(dir / "moving-yuv"), 2u);
    const LightField rendered = loadLightField(dir / "moving-yuv", {}, 1);
    const LightField pngs = loadLightField(dir / "moving-out", {}, 1);
    for (std::size_t i = 0; i < rendered.views.size(); ++i) {
        // The YUV frame is the render's colour in 4:2:0: the 8-bit PNG of the same render,
        // converted, is within its own rounding (about 2 codes at 10 bits).
        const CameraEntry& e = yuv_list.cameras[i];
        const YuvFrame frame =
            readYuvFrame(dir / "moving-yuv" / e.color_file, {24, 18, 10, ChromaFormat::Yuv420}, 1);
        const YuvFrame from_png = rgbToYuv(srgbEncoded(pngs.views[i].color), 10, e.yuv);
        for (const auto& [a, b] :
             {std::pair{&frame.y, &from_png.y}, std::pair{&frame.u, &from_png.u},
              std::pair{&frame.v, &from_png.v}}) {
            for (std::size_t p = 0; p < a->size(); ++p) {
                ASSERT_LE(std::abs(int((*a)[p]) - int((*b)[p])), 3) << e.camera.name << " " << p;
            }
        }
        for (std::size_t p = 0; p < pngs.views[i].depth.pixels.size(); ++p) {
            const float a = rendered.views[i].depth.pixels[p], b = pngs.views[i].depth.pixels[p];
            ASSERT_NEAR(a, b, 2e-4 * b * b + 1e-6) << p;  // 16-bit inverse depth over [0.5, 20]
        }
    }
}

// render --poses: frame k of each view is moved by line k of the trace, added to its own pose.
TEST(YuvRender, PoseTraceMovesTheViewsPerFrame) {
    const ScratchDir dir("yuv-poses");
    writeVideoLightField(dir / "lf", 8, ChromaFormat::Yuv420, 1, false);
    const fs::path trace = dir / "trace.csv";
    std::ofstream(trace) << "X,Y,Z,Yaw,Pitch,Roll\n0,0,0,0,0,0\n0.02,0.01,0,4,-2,1\n";
    const std::string views = (dir / "lf" / "cameras.json").string();
    const auto run =
        runOdibr("render " + (dir / "lf").string() + " --views " + views +
                 " --frames 0:2 --poses " + trace.string() + " --out " + (dir / "out").string());
    ASSERT_EQ(run.exit_code, 0) << run.err;
    // The same second pose written into a views file by hand.
    CameraList moved = readCameraList(views);
    for (CameraEntry& e : moved.cameras) {
        const YawPitchRoll a = mpegFromWorldFromCamera(e.camera.R_wc);
        e.camera.C += Vec3d(0.02, 0.01, 0);
        e.camera.R_wc = worldFromCameraFromMpeg({a.yaw_deg + 4, a.pitch_deg - 2, a.roll_deg + 1});
    }
    writeCameraList(dir / "moved.json", moved);
    const auto still =
        runOdibr("render " + (dir / "lf").string() + " --views " + (dir / "moved.json").string() +
                 " --out " + (dir / "still").string());
    ASSERT_EQ(still.exit_code, 0) << still.err;
    const auto unmoved = runOdibr("render " + (dir / "lf").string() + " --views " + views +
                                  " --out " + (dir / "unmoved").string());
    ASSERT_EQ(unmoved.exit_code, 0) << unmoved.err;
    // Camera files keep angles, not matrices: the renders agree to rounding, not bit for bit.
    const auto same = [&](const fs::path& a, const fs::path& b) {
        return psnr8(readImageFile(a).image, readImageFile(b).image);
    };
    for (const CameraEntry& e : moved.cameras) {
        const std::string& name = e.camera.name;
        EXPECT_GE(same(dir / "out" / (name + "_f0000.png"), dir / "unmoved" / (name + ".png")),
                  60.0);
        EXPECT_GE(same(dir / "out" / (name + "_f0001.png"), dir / "still" / (name + ".png")), 60.0);
        EXPECT_LT(same(dir / "out" / (name + "_f0001.png"), dir / "unmoved" / (name + ".png")),
                  40.0);
    }
    // A trace shorter than the frames is refused.
    const auto short_trace =
        runOdibr("render " + (dir / "lf").string() + " --views " + views +
                 " --frames 0:3 --poses " + trace.string() + " --out " + (dir / "short").string());
    EXPECT_NE(short_trace.exit_code, 0);
    EXPECT_NE(short_trace.err.find("poses"), std::string::npos) << short_trace.err;
}

}  // namespace
}  // namespace odibr
