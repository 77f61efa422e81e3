// odibr blender as a job: shards, a killed run resumed, a folder of another capture refused, clear
// errors, the world background's depth and video frames. Skipped where Blender is not installed.

#include <gtest/gtest.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "capture/child_process.h"
#include "odibr/camera_json.h"
#include "odibr/image_io.h"
#include "odibr/lightfield.h"
#include "odibr/metrics.h"
#include "test_support.h"

namespace odibr {
namespace {

namespace fs = std::filesystem;

class BlenderJob : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        if (!findProgram("blender")) return;
        s_dir = std::make_unique<test::ScratchDir>("blender-job");
        s_scene = s_dir->path() / "scene.blend";
        s_built = test::buildExampleScene(s_scene, "--animate");
    }
    static void TearDownTestSuite() { s_dir.reset(); }
    void SetUp() override {
        if (!findProgram("blender")) GTEST_SKIP() << "Blender is absent (scripts/install-deps.sh)";
        ASSERT_TRUE(s_built) << s_scene.string() << ".log";
    }

    // `odibr blender` of the scene into `out` with a small rig and its centre gt views.
    static std::string capture(const fs::path& out, const std::string& more = "") {
        const std::string samples =
            more.find("--samples") == std::string::npos ? " --samples 4" : "";
        return "blender " + s_scene.string() + " --out " + out.string() +
               " --rig plane:3:2:0.2 --res 32 --gt centre" + samples + " " + more;
    }
    static std::size_t depthFilesIn(const fs::path& dir) {
        std::size_t n = 0;
        std::error_code ec;
        for (const auto& f : fs::directory_iterator(dir, ec)) {
            n += f.path().filename().string().find("_depth.exr") != std::string::npos;
        }
        return n;
    }
    static const fs::path& whole() {
        return test::outputOnce("blender-whole", [](const fs::path& out) { return capture(out); });
    }

    static inline std::unique_ptr<test::ScratchDir> s_dir;
    static inline fs::path s_scene;
    static inline bool s_built = false;
};

TEST_F(BlenderJob, TwoShardsEqualOneRun) {
    const fs::path out = s_dir->path() / "shards";
    const auto first = test::runOdibr(capture(out, "--shard 1/2"));
    ASSERT_EQ(first.exit_code, 0) << first.err;
    EXPECT_NE(first.out.find("cameras.json follows once every shard has finished"),
              std::string::npos)
        << first.out;
    EXPECT_FALSE(fs::exists(out / "cameras.json"));
    const auto second = test::runOdibr(capture(out, "--shard 2/2"));
    ASSERT_EQ(second.exit_code, 0) << second.err;
    test::expectSameFiles(test::filesIn(whole()), test::filesIn(out));
    test::expectSameFiles(test::filesIn(whole() / "gt"), test::filesIn(out / "gt"));
    EXPECT_FALSE(fs::exists(out / ".blender"));
}

TEST_F(BlenderJob, AKilledRunResumesWithoutRenderingFinishedCameras) {
    const fs::path out = s_dir->path() / "killed";
    const std::vector<std::string> arguments = {
        "blender", s_scene.string(), "--out", out.string(), "--rig", "plane:3:2:0.2", "--res",
        "32",      "--samples",      "4",     "--gt",       "centre"};
    ASSERT_TRUE(test::killOdibrWhen(arguments, [&] { return depthFilesIn(out) >= 3; }))
        << "it finished before it was killed";
    std::map<std::string, fs::file_time_type> finished;
    for (const auto& f : fs::directory_iterator(out)) {
        if (f.is_regular_file()) finished[f.path().filename().string()] = f.last_write_time();
    }
    const std::size_t done = depthFilesIn(out);
    ASSERT_GE(done, 3u);
    ASSERT_LT(done, 6u);
    // What a kill in the middle of writing a file leaves (it may or may not have happened here).
    test::writeText(out / ".v000_color.tmp-lost_host-1-0.png", "partial");
    fs::create_directories(out / "gt");
    test::writeText(out / "gt" / ".A_front_depth.tmp-lost_host-1-0.exr", "partial");
    const std::string rerun = "blender " + s_scene.string() + " --out " + out.string() +
                              " --rig plane:3:2:0.2 --res 32 --samples 4 --gt centre";
    const auto resumed = test::runOdibr(rerun);
    ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
    EXPECT_NE(resumed.out.find(std::to_string(10 - done) + " rendered"), std::string::npos)
        << resumed.out;
    EXPECT_NE(resumed.out.find(std::to_string(done) + " found finished"), std::string::npos)
        << resumed.out;
    for (const auto& [name, time] : finished) {
        if (name.find("_depth.exr") == std::string::npos) continue;
        EXPECT_EQ(fs::last_write_time(out / name), time) << name << " was rendered again";
    }
    test::expectSameFiles(test::filesIn(whole()), test::filesIn(out));
    test::expectSameFiles(test::filesIn(whole() / "gt"), test::filesIn(out / "gt"));
    EXPECT_FALSE(fs::exists(out / ".blender")) << "what the killed run left is cleared";
}

TEST_F(BlenderJob, RefusesTheFolderOfAnotherCapture) {
    const fs::path out = s_dir->path() / "other";
    ASSERT_EQ(test::runOdibr(capture(out)).exit_code, 0);
    const auto again = test::runOdibr(capture(out, "--samples 5"));
    EXPECT_EQ(again.exit_code, 2);
    EXPECT_NE(again.err.find("blender_capture.json"), std::string::npos) << again.err;
    EXPECT_NE(again.err.find("samples"), std::string::npos) << again.err;
    EXPECT_NE(again.err.find("holds a capture made with 4"), std::string::npos) << again.err;
}

TEST_F(BlenderJob, SaysWhatIsWrongInOneLine) {
    const fs::path& dir = s_dir->path();
    const auto expectError = [&](const std::string& arguments, const std::string& text) {
        const auto r = test::runOdibr(arguments);
        EXPECT_EQ(r.exit_code, 2) << arguments;
        EXPECT_NE(r.err.find(text), std::string::npos) << arguments << "\n" << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    };
    expectError(capture(dir / "e1", "--blender /nonexistent/blender"),
                "--blender = /nonexistent/blender: not found on PATH");
    test::writeText(dir / "garbage.blend", "this is not a Blender file");
    expectError("blender " + (dir / "garbage.blend").string() + " --out " + (dir / "e2").string() +
                    " --rig plane:1:1:0.1 --res 16 --samples 1",
                "Blender cannot open it");
    const fs::path empty = dir / "empty.blend";
    ASSERT_EQ(std::system(("blender -b --factory-startup --python-expr \"import bpy; "
                           "bpy.ops.wm.read_factory_settings(use_empty=True); "
                           "bpy.ops.wm.save_as_mainfile(filepath='" +
                           empty.string() + "')\" > /dev/null 2>&1")
                              .c_str()),
              0);
    expectError("blender " + empty.string() + " --out " + (dir / "e3").string() +
                    " --rig plane:1:1:0.1 --res 16 --samples 1",
                "the scene has no geometry");
    expectError("blender " + (dir / "missing.blend").string() + " --out " + (dir / "e4").string() +
                    " --rig plane:1:1:0.1",
                "file not found");
    expectError("blender " + s_scene.string() + " --out " + (dir / "e5").string(),
                "give the rig: --rig SPEC or --cameras FILE");
    expectError(capture(dir / "e6", "--background far"),
                "--background = far: expected invalid or a distance");
}

// A scene modelled in centimetres (unit scale 0.01) is the same light field in metres.
TEST_F(BlenderJob, SceneUnitsBecomeMetres) {
    const fs::path& dir = s_dir->path();
    const fs::path scene = dir / "centimetres.blend";
    ASSERT_TRUE(test::buildExampleScene(scene, "--animate --unit 0.01")) << scene << ".log";
    const fs::path out = dir / "centimetres";
    const auto r = test::runOdibr("blender " + scene.string() + " --out " + out.string() +
                                  " --rig plane:3:2:0.2 --res 32 --samples 4 --gt centre");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const CameraList metres = readCameraList(whole() / "cameras.json");
    const CameraList centimetres = readCameraList(out / "cameras.json");
    ASSERT_EQ(metres.cameras.size(), centimetres.cameras.size());
    EXPECT_NEAR(centimetres.cameras[0].camera.depth_near, metres.cameras[0].camera.depth_near,
                1e-5 * metres.cameras[0].camera.depth_near);
    EXPECT_NEAR(centimetres.cameras[0].camera.depth_far, metres.cameras[0].camera.depth_far,
                1e-5 * metres.cameras[0].camera.depth_far);
    for (std::size_t i = 0; i < metres.cameras.size(); ++i) {
        const Image a = readImageFile(depthFileOf(whole(), metres.cameras[i])).image;
        const Image b = readImageFile(depthFileOf(out, centimetres.cameras[i])).image;
        ASSERT_EQ(a.pixels.size(), b.pixels.size());
        float worst = 0;
        for (std::size_t p = 0; p < a.pixels.size(); ++p) {
            worst = std::max(worst, std::abs(a.pixels[p] - b.pixels[p]) / a.pixels[p]);
        }
        EXPECT_LT(worst, 1e-5f) << metres.cameras[i].camera.name;
        const Image ca = readImageFile(colorFileOf(whole(), metres.cameras[i])).image;
        const Image cb = readImageFile(colorFileOf(out, centimetres.cameras[i])).image;
        EXPECT_GT(psnr8(ca, cb), 50.0) << metres.cameras[i].camera.name;
    }
}

// An equirectangular camera above the room's ceiling: its upper half sees the sky, which has no
// depth: invalid by default, on a sphere of the given radius when asked.
TEST_F(BlenderJob, TheSkyIsInvalidOrAsFarAsAsked) {
    const fs::path& dir = s_dir->path();
    const auto rig = test::runOdibr(
        "rig plane:1:1:0.1 --projection erp --res 32 --center 0,0,3 "
        "--out " +
        (dir / "above.json").string());
    ASSERT_EQ(rig.exit_code, 0) << rig.err;
    for (const std::string background : {"invalid", "50"}) {
        SCOPED_TRACE(background);
        const fs::path out = dir / ("sky-" + background);
        const auto r = test::runOdibr("blender " + s_scene.string() + " --out " + out.string() +
                                      " --cameras " + (dir / "above.json").string() +
                                      " --samples 1 --background " + background);
        ASSERT_EQ(r.exit_code, 0) << r.err;
        const CameraList list = readCameraList(out / "cameras.json");
        ASSERT_EQ(list.cameras.size(), 1u);
        const CameraEntry& entry = list.cameras.front();
        EXPECT_EQ(entry.has_invalid_depth, background == "invalid");
        const Image depth = readImageFile(depthFileOf(out, entry)).image;
        const float sky = depth.pixels[2 * std::size_t(depth.width)];                     // row 2
        const float ceiling = depth.pixels[std::size_t(depth.height - 3) * depth.width];  // below
        EXPECT_EQ(sky, background == "invalid" ? 0.0f : 50.0f);
        EXPECT_GT(ceiling, 1.5f);  // the ceiling, 1.5 m below the camera, seen slanted
        EXPECT_LT(ceiling, 20.0f);
        EXPECT_EQ(entry.camera.depth_far, background == "invalid" ? entry.camera.depth_far : 50.0);
    }
}

// --frames START:COUNT: a video light field whose frames follow the scene's animation.
TEST_F(BlenderJob, FramesFollowTheAnimation) {
    const fs::path out = s_dir->path() / "video";
    const auto r = test::runOdibr("blender " + s_scene.string() + " --out " + out.string() +
                                  " --rig plane:1:1:0.1 --projection erp --res 32 --samples 1 "
                                  "--frames 1:2");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const CameraList list = readCameraList(out / "cameras.json");
    EXPECT_EQ(list.frames, 2);
    const LightField first = loadLightField(out, {}, 0), second = loadLightField(out, {}, 1);
    ASSERT_EQ(first.views.size(), 1u);
    std::size_t moved = 0;
    const auto& a = first.views[0].depth.pixels;
    const auto& b = second.views[0].depth.pixels;
    for (std::size_t p = 0; p < a.size(); ++p) moved += std::abs(a[p] - b[p]) > 1e-3f;
    EXPECT_GT(moved, 0u) << "the sphere moves between frames 1 and 2";
    EXPECT_LT(moved, a.size() / 10) << "only the sphere moves";
}

}  // namespace
}  // namespace odibr
