// The player (play/): pose traces, cube faces of 360° views, and frames of `odibr play`
// against the exact truth of a synthetic scene.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "hard_case_support.h"
#include "odibr/error.h"
#include "odibr/image_io.h"
#include "odibr/metrics.h"
#include "odibr/play.h"
#include "odibr/synth.h"

namespace odibr {
namespace {

using namespace test;

TEST(Play, ReadsPoseTraces) {
    const test::ScratchDir dir("poses");
    test::writeText(dir / "ok.csv",
                    "X,Y,Z,Yaw,Pitch,Roll\n1,2,3,10,20,30\n\n 0.5 , 0 ,0,0,0,0\r\n");
    const std::vector<Pose> poses = readPoseTrace(dir / "ok.csv");
    ASSERT_EQ(poses.size(), 2u);
    EXPECT_EQ(poses[0].position, Vec3d(1, 2, 3));
    EXPECT_EQ(poses[0].angles.roll_deg, 30);
    EXPECT_EQ(poses[1].position.x(), 0.5);
    test::writeText(dir / "bad.csv", "1,2,3,4,5,6\n1,2,x,4,5,6\n");
    try {
        (void)readPoseTrace(dir / "bad.csv");
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_EQ(e.field(), "line 2");
        EXPECT_EQ(e.value(), "1,2,x,4,5,6");
    }
    test::writeText(dir / "empty.csv", "X,Y,Z,Yaw,Pitch,Roll\n");
    EXPECT_THROW((void)readPoseTrace(dir / "empty.csv"), Error);
    EXPECT_THROW((void)readPoseTrace(dir / "missing.csv"), Error);
}

TEST(Play, CubeFacesResampleAnEquirectangularView) {
    // A view of a sphere of radius 2 around the camera, coloured by direction.
    View erp;
    Camera& c = erp.entry.camera;
    c.name = "e";
    c.projection = Projection::Equirectangular;
    c.width = 256;
    c.height = 128;
    c.depth_near = 0.1;
    c.depth_far = 10;
    c.C = Vec3d(1, 2, 3);
    erp.color = Image(c.width, c.height, 3);
    erp.depth = Image(c.width, c.height, 1, 2.0f);
    for (int y = 0; y < c.height; ++y) {
        for (int x = 0; x < c.width; ++x) {
            const Vec3d d = c.rayDirection({x + 0.5, y + 0.5});
            for (int k = 0; k < 3; ++k) erp.color.at(x, y, k) = float(0.5 + 0.5 * d[k]);
        }
    }
    const std::vector<View> faces = cubeFacesOf(erp);
    ASSERT_EQ(faces.size(), 6u);
    for (const View& f : faces) {
        const Camera& cam = f.camera();
        EXPECT_EQ(cam.width, 64);
        EXPECT_EQ(cam.C, c.C);
        for (int y = 0; y < cam.height; y += 7) {
            for (int x = 0; x < cam.width; x += 7) {
                const Vec3d d = cam.rayDirection({x + 0.5, y + 0.5});
                // Planar depth of the sphere point, and its colour to within interpolation.
                EXPECT_NEAR(f.depth.at(x, y), 2.0 * d.dot(cam.axis()), 1e-5) << cam.name;
                for (int k = 0; k < 3; ++k) {
                    EXPECT_NEAR(f.color.at(x, y, k), 0.5 + 0.5 * d[k], 0.02) << cam.name;
                }
            }
        }
    }
}

// An extension of the synthetic room: 360° views of 256 × 128 at the centre and 10 cm out along
// each axis. `odibr play --gt` renders 64² frames (the extension's angular resolution) at the
// poses of exact truth views, one at the centre extension camera and one between cameras,
// turned; the frames written are compared with the truth. Measured, in dB and holes of 4096
// pixels, ray / warp: at the camera 26.35 / 26.55 and 0 / 0, between 24.78 / 24.68 and 24 / 0.
// The truth turned by 1° scores 15.1 dB against itself, so a frame from a wrong pose fails.
TEST(Play, FramesMatchTheTruthOfASyntheticRoom) {
    const ScratchDir dir("play-truth");
    const SynthScene room = makeScene("room");
    std::vector<Camera> extension;
    for (int k = 0; k < 7; ++k) {
        Vec3d at = Vec3d::Zero();
        if (k > 0) at[(k - 1) / 2] = k % 2 ? 0.1 : -0.1;
        extension.push_back(fullSphere(256, 128, at, 0, "e" + std::to_string(k)));
    }
    writeSyntheticViews(room, extension, 2, dir / "extension", "room");
    const CameraSettings s = cameraSettings(64, 64, 90);
    const std::vector<Camera> poses = {
        makeCamera(s, "at_e0", Vec3d::Zero(), worldFromCameraFromMpeg({})),
        makeCamera(s, "between", {0.03, -0.02, 0.01}, worldFromCameraFromMpeg({25, -10, 0}))};
    const double min_psnr[2] = {25.5, 24.0};
    const std::size_t max_holes[2] = {0, 40};  // none at the camera; at most 1 % between
    writeSyntheticViews(room, poses, 2, dir / "gt", "gt");
    for (const std::string method : {"ray", "warp"}) {
        const auto r =
            runOdibr("play " + (dir / "extension").string() + " --gt " + (dir / "gt").string() +
                     " --method " + method + " --out " + (dir / method).string());
        ASSERT_EQ(r.exit_code, 0) << r.err;
        for (std::size_t i = 0; i < poses.size(); ++i) {
            char name[32];
            std::snprintf(name, sizeof name, "frame%05zu", i);
            const FilmFiles files = filmFilesOf(name);
            const Image frame = readImageFile(dir / method / files.color).image;
            const Image holes = readImageFile(dir / method / files.holes).image;
            ASSERT_EQ(frame.width, 64);
            ASSERT_EQ(holes.pixels.size(), 64u * 64);
            std::vector<std::uint8_t> hole(holes.pixels.size());
            std::size_t count = 0;
            for (std::size_t p = 0; p < hole.size(); ++p) count += hole[p] = holes.pixels[p] > 0.5f;
            const Truth truth = truthOf(room, poses[i]);
            const std::string label = method + " " + poses[i].name;
            EXPECT_GE(psnr8(frame, srgbEncoded(truth.color), hole), min_psnr[i]) << label;
            EXPECT_LE(count, max_holes[i]) << label;
        }
    }
}

}  // namespace
}  // namespace odibr
