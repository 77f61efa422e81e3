// Importing a NeRF / instant-ngp transforms.json: the same light field written both ways (MPEG
// cameras.json and transforms.json with OpenGL camera axes) renders the same view.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "odibr/camera_json.h"
#include "odibr/image_io.h"
#include "odibr/lightfield.h"
#include "odibr/metrics.h"
#include "odibr/rig.h"
#include "odibr/synth.h"
#include "test_support.h"

namespace odibr {
namespace {

namespace fs = std::filesystem;
using namespace test;

TEST(NerfImport, TransformsJsonRendersAsTheNativeLightField) {
    const ScratchDir dir("nerf");
    const SynthScene scene = makeScene("room");
    CameraSettings settings;
    settings.width = settings.height = 64;
    settings.fov_deg = 90;
    settings.depth_near = 0.5, settings.depth_far = 20;
    const std::vector<Camera> rig = makeRig(parseRigSpec("icosphere:1:0.2"), settings);
    const fs::path native = dir / "native";
    writeSyntheticLightField(scene, rig, gtViews("centre", rig, settings), 2, native);
    const CameraList list = readCameraList(native / "cameras.json");

    // The same cameras as transforms.json: camera to world with OpenGL axes (y up, z back).
    nlohmann::json frames = nlohmann::json::array();
    for (const CameraEntry& e : list.cameras) {
        const Camera& c = e.camera;
        nlohmann::json m = nlohmann::json::array();
        for (int r = 0; r < 3; ++r) {
            m.push_back({c.R_wc(r, 0), -c.R_wc(r, 1), -c.R_wc(r, 2), c.C[r]});
        }
        m.push_back({0, 0, 0, 1});
        frames.push_back({{"file_path", "native/" + colorFileOf({}, e).filename().string()},
                          {"depth_file_path", "native/" + depthFileOf({}, e).filename().string()},
                          {"transform_matrix", m}});
    }
    const Camera& first = list.cameras.front().camera;
    const nlohmann::json transforms = {{"fl_x", first.fx}, {"fl_y", first.fy}, {"cx", first.cx},
                                       {"cy", first.cy},   {"w", first.width}, {"h", first.height},
                                       {"frames", frames}};
    std::ofstream(dir / "transforms.json") << transforms.dump(1);
    const auto run = runOdibr("convert " + (dir / "transforms.json").string() + " --out " +
                              (dir / "imported").string());
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.out.find(std::to_string(list.cameras.size()) + " cameras imported"),
              std::string::npos)
        << run.out;
    // Recognised by its content, not its name, and in a folder holding it.
    std::ofstream(dir / "transforms_train.json") << transforms.dump(1);
    for (const fs::path& source : {dir / "transforms_train.json", dir.path()}) {
        const fs::path out = dir / ("as-" + std::to_string(source.string().size()));
        const auto again = runOdibr("convert " + source.string() + " --out " + out.string());
        ASSERT_EQ(again.exit_code, 0) << source << ": " << again.err;
        EXPECT_EQ(readCameraList(out / "cameras.json").cameras.size(), list.cameras.size());
    }

    const CameraList imported = readCameraList(dir / "imported" / "cameras.json");
    ASSERT_EQ(imported.cameras.size(), list.cameras.size());
    for (std::size_t i = 0; i < list.cameras.size(); ++i) {
        const Camera &a = imported.cameras[i].camera, &b = list.cameras[i].camera;
        EXPECT_LT((a.C - b.C).norm(), 1e-9);
        EXPECT_LT((a.R_wc - b.R_wc).norm(), 1e-9);
        EXPECT_NEAR(a.fx, b.fx, 1e-9);
    }
    const fs::path views = native / "gt" / "cameras.json";
    for (const char* source : {"native", "imported"}) {
        const auto render =
            runOdibr("render " + (dir / source).string() + " --views " + views.string() +
                     " --out " + (dir / (std::string(source) + "-out")).string());
        ASSERT_EQ(render.exit_code, 0) << render.err;
    }
    for (const CameraEntry& view : readCameraList(views).cameras) {
        const std::string name = view.camera.name + ".png";
        const Image a = readImageFile(dir / "native-out" / name).image;
        const Image b = readImageFile(dir / "imported-out" / name).image;
        EXPECT_GE(psnr8(a, b), 45.0) << name;
        const Image holes =
            readImageFile(dir / "imported-out" / (view.camera.name + "_holes.png")).image;
        double hole_share = 0;
        for (const float h : holes.pixels) hole_share += h > 0.5f;
        EXPECT_LT(hole_share / double(holes.pixels.size()), 0.01) << name;
    }
    // A frame without depth is refused, naming the field.
    nlohmann::json no_depth = transforms;
    for (auto& frame : no_depth["frames"]) {
        frame["file_path"] = "../" + frame["file_path"].get<std::string>();
        frame["depth_file_path"] = "../" + frame["depth_file_path"].get<std::string>();
    }
    no_depth["frames"][1].erase("depth_file_path");
    fs::create_directories(dir / "bad");
    std::ofstream(dir / "bad" / "transforms.json") << no_depth.dump();
    const auto bad = runOdibr("convert " + (dir / "bad" / "transforms.json").string() + " --out " +
                              (dir / "bad-out").string());
    EXPECT_NE(bad.exit_code, 0);
    EXPECT_NE(bad.err.find("frames[1] depth_file_path"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace odibr
