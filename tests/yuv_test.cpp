// Raw planar YUV video: lossless round trips of colour and depth, frames read by offset, files
// of the wrong size refused with the sizes named, and a light field of .yuv files that loads
// and renders as its still-image original does.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>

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
// rounded-up chroma planes.
Image testColours(int w, int h, int frame) {
    Image rgb(w, h, 3);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            for (int c = 0; c < 3; ++c) {
                const double phase = 0.37 * x + 0.23 * y + 1.7 * c + 0.9 * frame;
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
        const YuvFrame frame = depthToYuv(depth, 16, chroma, 0.5, 10);
        const fs::path file = dir / "depth.yuv";
        writeYuvFile(file, {frame, frame});
        const YuvFormat format{40, 30, 16, chroma};
        EXPECT_EQ(fs::file_size(file), 2 * format.frameBytes());
        const YuvFrame read = readYuvFrame(file, format, 1);
        EXPECT_EQ(read.y, frame.y);
        const Image metres = depthFromYuv(read, 0.5, 10, true);
        EXPECT_EQ(metres.at(3, 4), 0.0f);
        EXPECT_EQ(depthToYuv(metres, 16, chroma, 0.5, 10).y, frame.y);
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
        for (float& c : kept.pixels) c = srgbToLinear(std::clamp(c, 0.0f, 1.0f));
        v.color = kept;
        const YuvFrame other = rgbToYuv(testColours(64, 64, 0), 10, e.yuv);
        writeYuvFile(dir / e.color_file, {other, colour});
        const YuvFrame depth =
            depthToYuv(v.depth, 16, ChromaFormat::Yuv400, e.camera.depth_near, e.camera.depth_far);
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

}  // namespace
}  // namespace odibr
