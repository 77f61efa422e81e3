// Synthetic video light fields: a moving scene rendered frame by frame scores as each frame
// rendered alone as a still, and a static scene gives identical frames.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <variant>
#include <vector>

#include "odibr/camera_json.h"
#include "odibr/error.h"
#include "odibr/evaluate.h"
#include "odibr/film.h"
#include "odibr/image_io.h"
#include "odibr/lightfield.h"
#include "odibr/play.h"
#include "odibr/render.h"
#include "odibr/rig.h"
#include "odibr/synth.h"
#include "test_support.h"

namespace odibr {
namespace {

namespace fs = std::filesystem;
using namespace test;

std::string bytesOf(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

// `odibr eval` of PRED against GT, as its JSON report.
nlohmann::json evalReport(const fs::path& pred, const fs::path& gt, const fs::path& json) {
    const CliResult run =
        runOdibr("eval " + pred.string() + " " + gt.string() + " --json " + json.string());
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return nlohmann::json::parse(readText(json));
}

// psnr_valid of a report's view, by name and frame (-1: a still's view).
double psnrValidOf(const nlohmann::json& report, const std::string& name, int frame) {
    for (const nlohmann::json& view : report.at("views")) {
        if (view.at("name") == name && view.value("frame", -1) == frame) {
            return view.at("psnr_valid").get<double>();
        }
    }
    ADD_FAILURE() << "no view " << name << " frame " << frame;
    return 0;
}

// The moving objects carry their textures along, and the motion repeats every 24 frames.
TEST(SynthVideo, MovingSceneCarriesItsTexturesAlong) {
    const auto object = [](const SynthScene& scene, const std::string& name) {
        for (const SynthObject& o : scene.objects) {
            if (o.name == name) return o;
        }
        ADD_FAILURE() << "no " << name;
        return SynthObject{};
    };
    const SynthScene first = makeScene("moving", 0), later = makeScene("moving", 7);
    const SynthObject ball0 = object(first, "moving ball"), ball7 = object(later, "moving ball");
    const Vec3d c0 = std::get<Sphere>(ball0.shape).centre,
                c7 = std::get<Sphere>(ball7.shape).centre;
    EXPECT_GT((c7 - c0).norm(), 1.0);
    int differs_in_place = 0;
    for (int i = 0; i < 50; ++i) {
        const Vec3d d =
            0.4 * Vec3d(std::sin(1.3 * i), std::cos(0.7 * i), std::sin(2.9 * i)).normalized();
        EXPECT_EQ(albedoAt(ball0.material.texture, c0 + d),
                  albedoAt(ball7.material.texture, c7 + d));
        differs_in_place +=
            albedoAt(ball0.material.texture, c0 + d) != albedoAt(ball0.material.texture, c7 + d);
    }
    // No accident of the pattern: the texture read at the same offsets from the old centre differs.
    EXPECT_GT(differs_in_place, 5);

    CameraSettings settings;
    settings.width = settings.height = 24;
    const Camera view = makeRig(parseRigSpec("plane:1:1:0.1"), settings).front();
    Image at0, at24, at3, depth;
    renderView(first, view, 1, at0, depth);
    renderView(makeScene("moving", 24), view, 1, at24, depth);
    renderView(makeScene("moving", 3), view, 1, at3, depth);
    EXPECT_EQ(at0.pixels, at24.pixels);
    EXPECT_NE(at0.pixels, at3.pixels);
}

// Ten frames of the moving scene through eight cameras, rendered with render --frames at three
// gt positions between the cameras and scored per frame by eval, against each frame written
// and rendered alone as a still light field. The two differ only in Depth_range (the video's
// spans every frame).
TEST(SynthVideo, MovingFramesScoreAsTheirStills) {
    constexpr int kFrames = 10;
    CameraSettings settings;
    settings.width = settings.height = 64;
    settings.fov_deg = 90;
    const std::vector<Camera> rig = makeRig(parseRigSpec("plane:4:2:0.1"), settings);
    const std::vector<Camera> gt = makeRig(parseRigSpec("plane:3:1:0.07"), settings);
    std::vector<SynthScene> frames;
    for (std::size_t k = 0; k < kFrames; ++k) frames.push_back(makeScene("moving", k));
    const ScratchDir dir("synth-video");
    const SynthLightFieldStats stats = writeSyntheticLightField(frames, rig, gt, 2, dir / "video");
    EXPECT_EQ(stats.rig.frames, std::size_t(kFrames));
    const CameraList written = readCameraList(dir / "video" / "cameras.json");
    EXPECT_EQ(written.frames, kFrames);
    EXPECT_EQ(written.cameras.front().color_file, rig.front().name + "_color_%04d.png");
    EXPECT_EQ(readCameraList(dir / "video" / "gt" / "cameras.json").frames, kFrames);

    const fs::path video_out = dir / "video-out";
    const CliResult render = runOdibr("render " + (dir / "video").string() + " --views " +
                                      (dir / "video" / "gt" / "cameras.json").string() + " --out " +
                                      video_out.string() + " --frames 0:10 --view-dependent off");
    ASSERT_EQ(render.exit_code, 0) << render.err;
    const nlohmann::json video =
        evalReport(video_out, dir / "video" / "gt", dir / "video-eval.json");
    ASSERT_EQ(video.at("views").size(), std::size_t(kFrames) * gt.size());

    // Each frame alone, as render would: loaded, rendered with the same options and scored.
    RenderOptions options;
    options.view_dependent = ViewDependent::Off;
    for (int k = 0; k < kFrames; ++k) {
        const fs::path still = dir / ("still" + std::to_string(k));
        writeSyntheticLightField(frames[std::size_t(k)], rig, gt, 2, still);
        const LightField truth = loadLightField(still / "gt");
        std::vector<double> from_still(gt.size());
        (void)renderViews(std::make_shared<const LightField>(loadLightField(still)),
                          truth.cameras(), options,
                          [&](std::size_t i, const Camera&, const Film& film, const ViewReport&) {
                              from_still[i] = evaluateFilm(film, truth.views[i]).psnr_valid;
                          });
        for (std::size_t i = 0; i < gt.size(); ++i) {
            const double from_video = psnrValidOf(video, gt[i].name, k);
            std::printf("frame %d %s: psnr_valid %.3f dB (video) %.3f dB (still)\n", k,
                        gt[i].name.c_str(), from_video, from_still[i]);
            EXPECT_NEAR(from_video, from_still[i], 0.2) << gt[i].name << " frame " << k;
            EXPECT_GT(from_video, 25.0) << gt[i].name << " frame " << k;
        }
    }

    // The ball and the cube move: every frame of a view differs from the one before, in more
    // pixels the further apart the frames are.
    const auto frameOf = [&](int k) {
        const std::string name = gt[1].name + frameFileName(kFilmFramePattern, std::size_t(k));
        return readImageFile(video_out / (name + ".png")).image;
    };
    const auto changedPixels = [](const Image& a, const Image& b) {
        int changed = 0;
        for (std::size_t p = 0; p < a.pixelCount(); ++p) {
            bool differs = false;
            for (int c = 0; c < 3; ++c) {
                differs = differs || std::abs(a.pixels[p * 3 + c] - b.pixels[p * 3 + c]) > 0.04f;
            }
            changed += differs;
        }
        return changed;
    };
    // Measured: 91 to 165 of the 4096 pixels from one frame to the next, 315 from 0 to 9.
    for (int k = 1; k < kFrames; ++k) {
        EXPECT_GE(changedPixels(frameOf(k - 1), frameOf(k)), 60) << "frames " << k - 1 << ", " << k;
    }
    EXPECT_GE(changedPixels(frameOf(0), frameOf(kFrames - 1)), 250);

    // --frames names the ground-truth frames the prediction shows; they must be there, as many.
    const std::string eval = "eval " + video_out.string() + " " + (dir / "video" / "gt").string();
    for (const char* frames_arg : {" --frames 1:10", " --frames 0:9"}) {
        const CliResult bad = runOdibr(eval + frames_arg);
        EXPECT_EQ(bad.exit_code, 2) << frames_arg;
        EXPECT_NE(bad.err.find("--frames"), std::string::npos) << bad.err;
    }
    const CliResult same = runOdibr(eval + " --frames 0:10");
    EXPECT_EQ(same.exit_code, 0) << same.err;
}

// A static scene written as a video holds the still's files, byte for byte, at every frame.
TEST(SynthVideo, StaticSceneGivesIdenticalFrames) {
    const ScratchDir dir("synth-static");
    const std::string common =
        "synth --scene room --rig plane:2:1:0.1 --res 32 --samples 1 --gt plane:1:1:0.1 --out ";
    const CliResult video = runOdibr(common + (dir / "video").string() + " --frames 3");
    ASSERT_EQ(video.exit_code, 0) << video.err;
    const CliResult still = runOdibr(common + (dir / "still").string());
    ASSERT_EQ(still.exit_code, 0) << still.err;
    for (const char* sub : {"", "gt"}) {
        const CameraList list = readCameraList(dir / "video" / sub / "cameras.json");
        EXPECT_EQ(list.frames, 3);
        for (const CameraEntry& entry : list.cameras) {
            const std::string& name = entry.camera.name;
            const std::string color = bytesOf(dir / "still" / sub / (name + "_color.png"));
            const std::string depth = bytesOf(dir / "still" / sub / (name + "_depth.exr"));
            ASSERT_FALSE(color.empty()) << name;
            for (int k = 0; k < 3; ++k) {
                const fs::path at = dir / "video" / sub;
                EXPECT_EQ(bytesOf(colorFileOf(at, entry, k)), color) << name << " frame " << k;
                EXPECT_EQ(bytesOf(depthFileOf(at, entry, k)), depth) << name << " frame " << k;
            }
        }
    }
    const CliResult none = runOdibr(common + (dir / "none").string() + " --frames 0");
    EXPECT_EQ(none.exit_code, 2);
    EXPECT_NE(none.err.find("--frames"), std::string::npos) << none.err;
    EXPECT_FALSE(fs::exists(dir / "none"));

    // A video rendered from it scores the same at every frame against a still ground truth,
    // with a row and pictures per frame.
    const fs::path out = dir / "out";
    const CliResult render = runOdibr("render " + (dir / "video").string() + " --views " +
                                      (dir / "video" / "gt" / "cameras.json").string() + " --out " +
                                      out.string() + " --frames 0:3");
    ASSERT_EQ(render.exit_code, 0) << render.err;
    const CliResult eval =
        runOdibr("eval " + out.string() + " " + (dir / "still" / "gt").string() + " --json " +
                 (dir / "eval.json").string() + " --heatmap --out " + (dir / "maps").string());
    ASSERT_EQ(eval.exit_code, 0) << eval.err;
    const nlohmann::json report = nlohmann::json::parse(readText(dir / "eval.json"));
    ASSERT_EQ(report.at("views").size(), 3u);
    for (int k = 0; k < 3; ++k) {
        const std::string name = "gt000" + frameFileName(kFilmFramePattern, std::size_t(k));
        EXPECT_NE(eval.out.find(name), std::string::npos) << eval.out;
        EXPECT_TRUE(fs::exists(dir / "maps" / (name + "_error.png"))) << name;
        EXPECT_EQ(psnrValidOf(report, "gt000", k), psnrValidOf(report, "gt000", 0));
    }
}

// Ground truth along a pose trace: frame k of a view is the view moved by pose k, as render
// --poses moves it; cameras.json keeps the unmoved view.
TEST(SynthVideo, GroundTruthFollowsAPoseTrace) {
    CameraSettings settings;
    settings.width = settings.height = 32;
    const Camera view = makeRig(parseRigSpec("plane:1:1:0.1"), settings).front();
    const SynthScene room = makeScene("room");
    const std::vector<Pose> poses = {{{0.1, 0.05, 0}, {10, 0, 0}}, {{0, -0.1, 0.05}, {0, 5, 2}}};
    const ScratchDir dir("synth-poses");
    (void)writeSyntheticViews({room, room}, {view}, 1, dir / "trace", "trace", false, poses);
    const CameraList list = readCameraList(dir / "trace" / "cameras.json");
    EXPECT_EQ(list.cameras.front().camera.C, view.C);
    for (std::size_t k = 0; k < poses.size(); ++k) {
        const fs::path still = dir / ("still" + std::to_string(k));
        (void)writeSyntheticViews(room, {cameraMovedBy(view, poses[k])}, 1, still, "still");
        EXPECT_EQ(bytesOf(colorFileOf(dir / "trace", list.cameras.front(), k)),
                  bytesOf(still / (view.name + "_color.png")))
            << "frame " << k;
    }
    EXPECT_THROW((void)writeSyntheticViews({room, room}, {view}, 1, dir / "short", "short", false,
                                           {poses[0]}),
                 Error);

    const fs::path trace = dir / "trace.csv";
    writeText(trace, "X,Y,Z,Yaw,Pitch,Roll\n0,0,0,0,0,0\n");
    const CliResult run =
        runOdibr("synth --scene room --rig plane:1:1:0.1 --res 16 --frames 2 --out " +
                 (dir / "cli").string() + " --poses " + trace.string());
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.err.find("trace.csv"), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(dir / "cli"));
}

}  // namespace
}  // namespace odibr
