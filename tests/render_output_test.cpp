// What `odibr render` leaves in its output folder: one file per output name, pose traces that move
// absolute frames, far-plane depth that stays valid depth, a memory budget that holds for both
// layers, the depth-edge band's memory in proportion to the band, and nothing of a render that
// failed part-way.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "odibr/camera_json.h"
#include "odibr/image_io.h"
#include "odibr/lightfield.h"
#include "test_support.h"

namespace odibr {
namespace {

namespace fs = std::filesystem;
using namespace test;

const fs::path kVideo = fs::path(ODIBR_SOURCE_DIR) / "data" / "moving_sphere";

std::string bytesOf(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

nlohmann::json reportOf(const fs::path& out) {
    return nlohmann::json::parse(readText(out / "report.json"));
}

// A synthetic light field of `rig` at `res`² in DIR/lf, and its own cameras as the views.
fs::path synthInputs(const ScratchDir& dir, const std::string& scene, const std::string& rig,
                     int res) {
    const fs::path lf = dir / "lf";
    const auto r = runOdibr("synth --scene " + scene + " --rig " + rig + " --res " +
                            std::to_string(res) + " --samples 1 --out " + lf.string());
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return lf;
}

// Line k of a pose trace moves frame k, whichever frames are rendered: frames 2 and 3 rendered
// alone (in one process and as a tiled job) are the bytes of frames 2 and 3 of the whole run.
TEST(RenderOutput, PoseTraceLinesMoveTheirOwnFrames) {
    const ScratchDir dir("poses-absolute");
    const std::string base = "render " + kVideo.string() + " --views " +
                             (kVideo / "gt" / "cameras.json").string() + " --poses " +
                             (kVideo / "trace.csv").string();
    const auto all = runOdibr(base + " --frames 0:4 --out " + (dir / "all").string());
    ASSERT_EQ(all.exit_code, 0) << all.err;
    for (const std::string& extra : {std::string(), std::string(" --tiles 2x1")}) {
        const fs::path part = dir / ("part" + std::to_string(extra.size()));
        const auto r = runOdibr(base + " --frames 2:2" + extra + " --out " + part.string());
        ASSERT_EQ(r.exit_code, 0) << r.err;
        for (const std::string view : {"gt000", "gt001"}) {
            for (int k = 0; k < 2; ++k) {
                const std::string name = view + "_f000" + std::to_string(k);
                const std::string whole = view + "_f000" + std::to_string(k + 2);
                for (const std::string suffix : {".png", "_depth.exr", "_holes.png"}) {
                    EXPECT_TRUE(bytesOf(part / (name + suffix)) ==
                                bytesOf(dir / "all" / (whole + suffix)))
                        << name << suffix << " against " << whole << extra;
                }
            }
        }
    }
    // The trace must reach the last rendered frame.
    const fs::path trace = dir / "three.csv";
    writeText(trace, "X,Y,Z,Yaw,Pitch,Roll\n0,0,0,0,0,0\n0,0,0,0,0,0\n0,0,0,0,0,0\n");
    const auto short_trace = runOdibr(
        "render " + kVideo.string() + " --views " + (kVideo / "gt" / "cameras.json").string() +
        " --poses " + trace.string() + " --frames 2:2 --out " + (dir / "short").string());
    EXPECT_EQ(short_trace.exit_code, 2);
    EXPECT_NE(short_trace.err.find("poses"), std::string::npos) << short_trace.err;
    EXPECT_FALSE(fs::exists(dir / "short"));
}

// Views whose output files would share a name (v's hole mask is v_holes.png, v_holes's colour
// too; w's disk pattern is w_disks.png, w_disks's colour too) are refused before anything is
// written.
TEST(RenderOutput, ViewsWhoseFilesCollideAreRefused) {
    const ScratchDir dir("collisions");
    const fs::path still = synthInputs(dir, "plane", "plane:1:1:0.1", 16);
    struct Case {
        fs::path lf;
        std::vector<std::string> names;
        std::string extra;
    };
    for (const Case& c : {Case{still, {"v", "v_holes"}, ""},
                          Case{still, {"w_disks", "w"}, " --debug disk-pattern"}}) {
        const CameraList inputs = readCameraList(c.lf / "cameras.json");
        CameraList views;
        for (const std::string& name : c.names) {
            CameraEntry entry = inputs.cameras.front();
            entry.camera.name = name;
            views.cameras.push_back(entry);
        }
        writeCameraList(dir / "views.json", views);
        const fs::path out = dir / "out";
        const auto r = runOdibr("render " + c.lf.string() + " --views " +
                                (dir / "views.json").string() + c.extra + " --out " + out.string());
        EXPECT_EQ(r.exit_code, 2) << c.names[1];
        EXPECT_NE(r.err.find("'" + c.names[0] + "'"), std::string::npos) << r.err;
        EXPECT_NE(r.err.find("'" + c.names[1] + "'"), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(out)) << c.names[1];
    }
}

// YUV output with the disk pattern: each view's pattern in a file of its own.
TEST(RenderOutput, DiskPatternsOfYuvViewsKeepTheirOwnFiles) {
    const ScratchDir dir("yuv-disks");
    const fs::path lf = synthInputs(dir, "plane", "plane:2:1:0.1", 16);
    const auto r =
        runOdibr("render " + lf.string() + " --views " + (lf / "cameras.json").string() +
                 " --out-format yuv --debug disk-pattern --out " + (dir / "out").string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out" / "_disks.png"));
    const Image first = readImageFile(dir / "out" / "v000_disks.png").image;
    const Image second = readImageFile(dir / "out" / "v001_disks.png").image;
    EXPECT_NE(first.pixels, second.pixels) << "each view sees its own input's window";
}

// Depth at the far plane is depth: a wall exactly at the declared far plane rendered as YUV, and
// a light field with one pixel without depth converted to PNG and YUV, read back with the
// invalid pixels they had (only missing depth takes code 0).
TEST(RenderOutput, FarPlaneDepthStaysValidInYuvAndConvertedFiles) {
    const ScratchDir dir("far-plane");
    const fs::path lf = synthInputs(dir, "plane", "plane:1:1:0.1", 16);
    CameraList list = readCameraList(lf / "cameras.json");
    CameraEntry& entry = list.cameras.front();
    entry.camera.depth_near = 1.0;
    entry.camera.depth_far = 2.0;  // the wall's depth
    entry.has_invalid_depth = true;
    writeCameraList(lf / "cameras.json", list);
    Image depth = readImageFile(lf / entry.depth_file).image;
    ASSERT_FLOAT_EQ(depth.at(5, 5), 2.0f);
    depth.at(5, 5) = 0;
    writeImageFile(lf / entry.depth_file, depth, SampleType::Float);
    ASSERT_EQ(loadLightField(lf).views.front().invalid_depth, 1u);

    for (const std::string to : {"png", "yuv"}) {
        const fs::path out = dir / ("converted-" + to);
        const auto r =
            runOdibr("convert " + lf.string() + " --to " + to + " --out " + out.string());
        ASSERT_EQ(r.exit_code, 0) << r.err;
        EXPECT_EQ(loadLightField(out).views.front().invalid_depth, 1u) << to;
    }
    // Holes kept (not filled), so that they are the only pixels without depth.
    const std::string render = "render " + lf.string() + " --views " +
                               (lf / "cameras.json").string() + " --inpaint none --out ";
    const auto png = runOdibr(render + (dir / "png").string());
    const auto yuv = runOdibr(render + (dir / "yuv").string() + " --out-format yuv");
    ASSERT_EQ(png.exit_code, 0) << png.err;
    ASSERT_EQ(yuv.exit_code, 0) << yuv.err;
    const Image holes = readImageFile(dir / "png" / "v000_holes.png").image;
    const auto hole_count = std::size_t(std::count(holes.pixels.begin(), holes.pixels.end(), 1.0f));
    EXPECT_LT(hole_count, 4u);
    EXPECT_EQ(loadLightField(dir / "yuv").views.front().invalid_depth, hole_count);
}

// A light field whose depth covers a tenth of each image: a budget just below the scenes a view
// needs is refused before the output folder exists (the estimate counts the per-pixel maps too).
TEST(RenderOutput, MemoryBudgetIsRefusedUpFrontForSparseDepth) {
    const ScratchDir dir("sparse-budget");
    const fs::path lf = synthInputs(dir, "plane", "plane:2:2:0.1", 64);
    for (const CameraEntry& e : readCameraList(lf / "cameras.json").cameras) {
        Image depth = readImageFile(lf / e.depth_file).image;
        for (int y = 0; y < depth.height; ++y) {
            for (int x = 0; x < depth.width; ++x) {
                if (x % 10 != 0) depth.at(x, y) = 0;
            }
        }
        writeImageFile(lf / e.depth_file, depth, SampleType::Float);
    }
    const std::string render = "render " + lf.string() + " --views " +
                               (lf / "cameras.json").string() + " --method ray --only v000";
    const auto fits = runOdibr(render + " --out " + (dir / "fits").string());
    ASSERT_EQ(fits.exit_code, 0) << fits.err;
    const auto peak = reportOf(dir / "fits").at("ray").at("scene_bytes_peak").get<std::size_t>();
    const auto tight = runOdibr(render + " --max-memory " + std::to_string(peak - 1) + " --out " +
                                (dir / "tight").string());
    EXPECT_EQ(tight.exit_code, 2) << tight.err;
    EXPECT_NE(tight.err.find("max-memory"), std::string::npos) << tight.err;
    EXPECT_FALSE(fs::exists(dir / "tight"));
}

// With a view-dependent layer, both layers' scenes together stay within the budget: a budget
// below what the two need at once is refused up front; a larger one holds.
TEST(RenderOutput, MemoryBudgetBoundsBothLayersTogether) {
    const ScratchDir dir("layer-budget");
    const fs::path lf = synthInputs(dir, "mirror", "icosphere:1:0.4", 48);
    const std::string render = "render " + lf.string() + " --views " +
                               (lf / "cameras.json").string() +
                               " --only v000 --view-dependent on --method ray";
    const auto free = runOdibr(render + " --out " + (dir / "free").string());
    ASSERT_EQ(free.exit_code, 0) << free.err;
    const nlohmann::json report = reportOf(dir / "free");
    const auto flagged =
        report.at("view_dependent").at("flagged_fraction").get<std::vector<double>>();
    ASSERT_GT(*std::max_element(flagged.begin(), flagged.end()), 0.0) << "a mirror to layer";
    const auto both = report.at("ray").at("scene_bytes_peak").get<std::size_t>();
    const auto below = runOdibr(render + " --max-memory " + std::to_string(both - 1) + " --out " +
                                (dir / "below").string());
    EXPECT_EQ(below.exit_code, 2) << below.err;
    EXPECT_FALSE(fs::exists(dir / "below"));
    const std::size_t budget = both + both / 2;
    const auto within = runOdibr(render + " --max-memory " + std::to_string(budget) + " --out " +
                                 (dir / "within").string());
    ASSERT_EQ(within.exit_code, 0) << within.err;
    EXPECT_LE(reportOf(dir / "within").at("ray").at("scene_bytes_peak").get<std::size_t>(), budget);
}

// The sub-pixel pass of the depth-edge band holds its sub-pixels per tile: a 1024 × 512 panorama
// rendered in one of 16 tiles needs hardly more memory at 4 × 4 sub-pixels than without them
// (a whole-view film of 4 × 4 sub-pixels would be 170 MB).
TEST(RenderOutput, EdgeBandMemoryFollowsTheBandNotTheView) {
    const ScratchDir dir("band-memory");
    const fs::path lf = synthInputs(dir, "room", "icosphere:1:0.3", 32);
    CameraEntry view;
    view.camera.name = "pano";
    view.camera.projection = Projection::Equirectangular;
    view.camera.width = 1024, view.camera.height = 512;
    view.camera.depth_near = 0.1, view.camera.depth_far = 20;
    CameraList views;
    views.cameras.push_back(view);
    writeCameraList(dir / "views.json", views);
    const auto peak = [&](int s) {
        return peakMemoryOfOdibr("render " + lf.string() + " --views " +
                                 (dir / "views.json").string() + " --tiles 4x4 --shard 6/16 " +
                                 "--edge-subdivision " + std::to_string(s) + " --out " +
                                 (dir / ("s" + std::to_string(s))).string());
    };
    const std::size_t plain = peak(1), fine = peak(4);
    ASSERT_GT(plain, 0u);
    ASSERT_GT(fine, 0u);
    EXPECT_LT(double(fine), double(plain) + 40e6) << plain << " → " << fine << " bytes";
}

// A video whose third frame cannot be loaded fails with nothing of it in the output folder:
// neither the frames before it, nor a folder it created.
TEST(RenderOutput, AVideoThatFailsPartWayLeavesNothing) {
    const ScratchDir dir("video-fails");
    fs::copy(kVideo, dir / "lf", fs::copy_options::recursive);
    fs::remove(dir / "lf" / "v003_depth_0002.exr");
    const std::string render = "render " + (dir / "lf").string() + " --views " +
                               (dir / "lf" / "gt" / "cameras.json").string() + " --frames 0:4";
    const auto fresh = runOdibr(render + " --out " + (dir / "fresh").string());
    EXPECT_EQ(fresh.exit_code, 2) << fresh.err;
    EXPECT_NE(fresh.err.find("v003_depth_0002.exr"), std::string::npos) << fresh.err;
    EXPECT_FALSE(fs::exists(dir / "fresh"));
    // A folder that was there keeps what it held, and only that.
    fs::create_directories(dir / "kept");
    writeText(dir / "kept" / "notes.txt", "mine");
    const auto kept = runOdibr(render + " --out-format yuv --out " + (dir / "kept").string());
    EXPECT_EQ(kept.exit_code, 2) << kept.err;
    std::vector<std::string> left;
    for (const auto& e : fs::directory_iterator(dir / "kept")) left.push_back(e.path().filename());
    EXPECT_EQ(left, std::vector<std::string>{"notes.txt"});
}

}  // namespace
}  // namespace odibr
