// Camera conventions, each proven against an independent statement of it, and the cameras'
// hard cases: gimbal lock, views straight up and down, anisotropic and off-centre intrinsics,
// and the equirectangular seam and poles, in projection and rendered by both renderers.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "hard_case_support.h"
#include "odibr/camera.h"
#include "odibr/camera_convert.h"
#include "odibr/camera_json.h"
#include "test_support.h"

namespace odibr {
namespace {

using namespace test;

Camera perspective(int w, int h, double fx, double fy, double cx, double cy) {
    Camera c;
    c.width = w, c.height = h, c.fx = fx, c.fy = fy, c.cx = cx, c.cy = cy;
    return c;
}

Camera equirect(int w, int h) {
    Camera c;
    c.projection = Projection::Equirectangular;
    c.width = w, c.height = h;
    return c;
}

void expectNear(const Mat3d& a, const Mat3d& b, double tolerance) {
    EXPECT_LT((a - b).cwiseAbs().maxCoeff(), tolerance) << a << "\nvs\n" << b;
}

// The shared dataset states every camera twice: MPEG JSON and explicit OpenCV K, R, t. The
// OpenCV pixel is computed here straight from the matrices, not through odibr's conversions.
void checkMpegAgainstOpenCv(const std::filesystem::path& dir) {
    const CameraList mpeg = readCameraList(dir / "cameras.json");
    std::ifstream in(dir / "cameras_opencv.json");
    const auto opencv = nlohmann::json::parse(in);
    ASSERT_EQ(opencv["cameras"].size(), mpeg.cameras.size());
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> coordinate(-4, 4);
    int checked = 0;
    double worst = 0;
    for (const auto& cv : opencv["cameras"]) {
        const auto it = std::find_if(mpeg.cameras.begin(), mpeg.cameras.end(), [&](auto& e) {
            return e.camera.name == cv["name"].get<std::string>();
        });
        ASSERT_NE(it, mpeg.cameras.end());
        const Camera& cam = it->camera;
        Mat3d K, R;
        Vec3d t;
        for (int r = 0; r < 3; ++r) {
            t[r] = cv["t"][r];
            for (int c = 0; c < 3; ++c) K(r, c) = cv["K"][r][c], R(r, c) = cv["R"][r][c];
        }
        for (int n = 0; n < 2000; ++n) {
            const Vec3d X(coordinate(rng), coordinate(rng), coordinate(rng));
            const Vec3d x = R * X + t;
            if (x.z() < 0.1) continue;
            const Vec2d cv_pixel(K(0, 0) * x.x() / x.z() + K(0, 2),
                                 K(1, 1) * x.y() / x.z() + K(1, 2));
            const auto mine = cam.projectCamera(cam.toCamera(X));
            ASSERT_TRUE(mine.has_value());
            // OpenCV puts pixel centres on integers, odibr on half-integers.
            worst = std::max(worst, (*mine - Vec2d(0.5, 0.5) - cv_pixel).norm());
            EXPECT_NEAR(cam.depthOf(cam.toCamera(X)), x.z(), 1e-9);
            ++checked;
        }
    }
    EXPECT_GT(checked, 1000);
    EXPECT_LT(worst, 1e-6) << "max pixel difference between MPEG and OpenCV readings";
}

TEST(CameraConventions, MpegJsonMatchesExplicitOpenCvMatricesOnRig) {
    ODIBR_REQUIRE_SHARED(dir, "classroom_ico42_256");
    checkMpegAgainstOpenCv(dir);
}

TEST(CameraConventions, MpegJsonMatchesExplicitOpenCvMatricesOnGroundTruthViews) {
    ODIBR_REQUIRE_SHARED(dir, "classroom_ico42_256");
    checkMpegAgainstOpenCv(dir / "gt");
}

TEST(CameraConventions, MpegAxesYawLeftPitchDownRollClockwise) {
    // Camera looks along world +X at zero rotation; yaw 90 turns it to +Y (left).
    Mat3d R = worldFromCameraFromMpeg({0, 0, 0});
    EXPECT_LT((R.col(2) - Vec3d(1, 0, 0)).norm(), 1e-12);   // forward
    EXPECT_LT((R.col(0) - Vec3d(0, -1, 0)).norm(), 1e-12);  // image right = world −Y
    EXPECT_LT((R.col(1) - Vec3d(0, 0, -1)).norm(), 1e-12);  // image down = world −Z
    R = worldFromCameraFromMpeg({90, 0, 0});
    EXPECT_LT((R.col(2) - Vec3d(0, 1, 0)).norm(), 1e-12);
    R = worldFromCameraFromMpeg({0, 30, 0});  // positive pitch looks down
    EXPECT_NEAR(R.col(2).z(), -std::sin(radians(30)), 1e-12);
    R = worldFromCameraFromMpeg({0, 0, 90});  // roll about the forward axis
    EXPECT_LT((R.col(2) - Vec3d(1, 0, 0)).norm(), 1e-12);
    EXPECT_LT((R.col(0) - Vec3d(0, 0, -1)).norm(), 1e-12);
}

TEST(CameraConventions, MpegAnglesRoundTripIncludingGimbalLock) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> yaw(-179, 179), pitch(-89, 89), roll(-179, 179);
    for (int i = 0; i < 500; ++i) {
        const YawPitchRoll a{yaw(rng), pitch(rng), roll(rng)};
        const YawPitchRoll b = mpegFromWorldFromCamera(worldFromCameraFromMpeg(a));
        EXPECT_NEAR(a.yaw_deg, b.yaw_deg, 1e-9);
        EXPECT_NEAR(a.pitch_deg, b.pitch_deg, 1e-9);
        EXPECT_NEAR(a.roll_deg, b.roll_deg, 1e-9);
    }
    for (const double p : {90.0, -90.0}) {
        for (const double r : {0.0, 30.0, 180.0}) {
            const Mat3d R = worldFromCameraFromMpeg({40, p, r});
            expectNear(worldFromCameraFromMpeg(mpegFromWorldFromCamera(R)), R, 1e-12);
        }
    }
    const Mat3d flipped = worldFromCameraFromMpeg({10, 20, 180});
    expectNear(worldFromCameraFromMpeg(mpegFromWorldFromCamera(flipped)), flipped, 1e-12);
}

// Angles as files hold them (a few decimals) are written back as they were, so that a camera
// file read, written and read again gives the same rotation matrices bit for bit.
TEST(CameraConventions, WrittenAnglesReadBackIntoTheSameRotation) {
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> decimals(0, 6);
    std::uniform_real_distribution<double> yaw(-180, 180), pitch(-89, 89), roll(-180, 180);
    const auto asInFile = [&](double v) {
        char text[32];
        std::snprintf(text, sizeof text, "%.*f", decimals(rng), v);
        return std::strtod(text, nullptr);
    };
    CameraList list;
    for (int i = 0; i < 300; ++i) {
        const YawPitchRoll a{asInFile(yaw(rng)), asInFile(pitch(rng)), asInFile(roll(rng))};
        CameraEntry entry;
        entry.camera = perspective(8, 8, 8, 8, 4, 4);
        entry.camera.name = "c" + std::to_string(i);
        entry.camera.depth_near = 1;
        entry.camera.depth_far = 2;
        entry.camera.R_wc = worldFromCameraFromMpeg(a);
        const YawPitchRoll b = mpegAnglesOf(entry.camera.R_wc);
        EXPECT_TRUE(worldFromCameraFromMpeg(b) == entry.camera.R_wc)
            << a.yaw_deg << " " << a.pitch_deg << " " << a.roll_deg << " → " << b.yaw_deg << " "
            << b.pitch_deg << " " << b.roll_deg;
        list.cameras.push_back(entry);
    }
    const CameraList back = parseCameraList(cameraListText(list), "angles.json");
    ASSERT_EQ(back.cameras.size(), list.cameras.size());
    for (std::size_t i = 0; i < list.cameras.size(); ++i)
        EXPECT_TRUE(back.cameras[i].camera.R_wc == list.cameras[i].camera.R_wc) << i;
}

TEST(CameraConventions, OpenCvAndOpenGlRoundTrips) {
    Camera c = perspective(640, 480, 500, 510, 321.5, 238.25);
    c.R_wc = worldFromCameraFromMpeg({33, -12, 5});
    c.C = Vec3d(1.5, -2, 0.25);

    Camera from_cv = perspective(640, 480, 0, 0, 0, 0);
    setPoseFromOpenCv(from_cv, toOpenCv(c));
    setIntrinsicsFromOpenCvK(from_cv, toOpenCvK(c));
    expectNear(from_cv.R_wc, c.R_wc, 1e-12);
    EXPECT_LT((from_cv.C - c.C).norm(), 1e-12);
    EXPECT_DOUBLE_EQ(from_cv.cx, c.cx);
    EXPECT_DOUBLE_EQ(toOpenCvK(c)(0, 2), 321.0);  // integer pixel centres

    Camera from_gl;
    setPoseFromOpenGl(from_gl, toOpenGlCameraToWorld(c));
    expectNear(from_gl.R_wc, c.R_wc, 1e-12);
    // OpenGL cameras look down their −Z axis with +Y up.
    const Mat4d gl = toOpenGlCameraToWorld(c);
    EXPECT_LT((-gl.block<3, 1>(0, 2) - c.axis()).norm(), 1e-12);
    EXPECT_LT((gl.block<3, 1>(0, 1) + c.R_wc.col(1)).norm(), 1e-12);
}

TEST(CameraConventions, PixelCentresAreHalfIntegers) {
    const Camera c = perspective(4, 2, 2, 2, 2, 1);
    // The principal point at (W/2, H/2) is the corner shared by the four central pixels.
    const auto px = c.projectCamera({0, 0, 1});
    EXPECT_DOUBLE_EQ(px->x(), 2.0);
    EXPECT_DOUBLE_EQ(px->y(), 1.0);
    const Vec3d d = c.directionCamera({0.5, 0.5});  // centre of pixel (0, 0)
    EXPECT_DOUBLE_EQ(d.x(), -0.75);
    EXPECT_DOUBLE_EQ(d.y(), -0.25);
}

TEST(CameraProjection, PerspectiveProjectUnprojectIdentity) {
    Camera c = perspective(320, 200, 250, 260, 161.3, 97.2);
    c.R_wc = worldFromCameraFromMpeg({12, 7, -3});
    c.C = Vec3d(0.3, -0.2, 1.1);
    for (const bool distorted : {false, true}) {
        if (distorted) c.distortion = {-0.21, 0.05, 0.001, -0.0015, -0.004};
        for (int y = 0; y < c.height; y += 7) {
            for (int x = 0; x < c.width; x += 7) {
                const Vec2d px(x + 0.5, y + 0.5);
                const double depth = 0.3 + 0.01 * x;
                const auto back = c.project(c.unproject(px, depth));
                ASSERT_TRUE(back.has_value());
                EXPECT_LT((back->pixel - px).norm(), 1e-9) << x << "," << y;
                EXPECT_NEAR(back->depth, depth, 1e-12 * depth);
            }
        }
    }
}

TEST(CameraProjection, EquirectangularProjectUnprojectIdentityAndAxes) {
    Camera c = equirect(64, 32);
    c.R_wc = worldFromCameraFromMpeg({-40, 10, 0});
    for (int y = 0; y < c.height; ++y) {
        for (int x = 0; x < c.width; ++x) {
            const Vec2d px(x + 0.5, y + 0.5);
            const auto back = c.project(c.unproject(px, 2.5));
            ASSERT_TRUE(back.has_value());
            EXPECT_LT((back->pixel - px).norm(), 1e-9);
            EXPECT_NEAR(back->depth, 2.5, 1e-12);  // equirectangular depth is distance
        }
    }
    // The image centre looks forward; the left quarter looks left (MPEG longitude +90°).
    const Camera e = equirect(64, 32);
    EXPECT_LT((e.directionCamera({32, 16}) - Vec3d(0, 0, 1)).norm(), 1e-12);
    EXPECT_LT((e.directionCamera({16, 16}) - Vec3d(-1, 0, 0)).norm(), 1e-12);
    EXPECT_LT((e.directionCamera({32, 0}) - Vec3d(0, -1, 0)).norm(), 1e-12);  // top = up
    // Straight back lands on the seam column 0 exactly once.
    const auto seam = e.projectCamera({0, 0, -1});
    EXPECT_GE(seam->x(), 0.0);
    EXPECT_LT(seam->x(), 64.0);
}

double maxDifference(const Mat3d& a, const Mat3d& b) {
    return (a - b).cwiseAbs().maxCoeff();
}

// Pitch ±90° (and within 1e-9° of it), roll and yaw ±180°: angles → matrix → angles → matrix
// and the JSON round trip reproduce the rotation within 1e-12 per entry; the angles are finite
// and in range.
TEST(HardCases, GimbalLockRotationsRoundTrip) {
    std::vector<YawPitchRoll> angles;
    for (const double pitch :
         {90.0, -90.0, 90 - 1e-9, -90 + 1e-9, 90 - 1e-7, -90 + 1e-6, 89.9999, -89.999}) {
        for (const double yaw : {-180.0, -90.0, 0.0, 37.0, 180.0}) {
            for (const double roll : {-180.0, 0.0, 45.0, 180.0})
                angles.push_back({yaw, pitch, roll});
        }
    }
    for (const double pitch : {0.0, 20.0, -45.0}) angles.push_back({180, pitch, 180});
    CameraList list;
    for (const YawPitchRoll& a : angles) {
        const Mat3d R = worldFromCameraFromMpeg(a);
        const YawPitchRoll b = mpegFromWorldFromCamera(R);
        ASSERT_TRUE(std::isfinite(b.yaw_deg) && std::isfinite(b.pitch_deg) &&
                    std::isfinite(b.roll_deg));
        EXPECT_LE(std::abs(b.pitch_deg), 90.0);
        EXPECT_LE(std::abs(b.yaw_deg), 180.0);
        EXPECT_LE(std::abs(b.roll_deg), 180.0);
        EXPECT_LE(maxDifference(worldFromCameraFromMpeg(b), R), 1e-12)
            << a.yaw_deg << " " << a.pitch_deg << " " << a.roll_deg << " → " << b.yaw_deg << " "
            << b.pitch_deg << " " << b.roll_deg;
        CameraEntry entry;
        entry.camera =
            makeCamera(cameraSettings(8, 8), "c" + std::to_string(list.cameras.size()), {}, R);
        list.cameras.push_back(entry);
    }
    const CameraList back = parseCameraList(cameraListText(list), "lock.json");
    ASSERT_EQ(back.cameras.size(), list.cameras.size());
    for (std::size_t i = 0; i < list.cameras.size(); ++i) {
        EXPECT_LE(maxDifference(back.cameras[i].camera.R_wc, list.cameras[i].camera.R_wc), 1e-12)
            << i;
    }
}

// Inputs and views looking straight down (pitch 90°) and straight up (pitch −90°, roll 180°)
// at a floor and a ceiling render within the usual tolerances.
TEST_P(BothRenderers, StraightUpAndDownViews) {
    const std::string method = GetParam();
    SynthScene scene;
    scene.objects.push_back({"floor",
                             Quad{{-20, -20, -1}, {40, 0, 0}, {0, 40, 0}},
                             {noiseTexture({0.7, 0.6, 0.4}, {0.2, 0.3, 0.5}, 0.3), 0}});
    scene.objects.push_back({"ceiling",
                             Quad{{-20, -20, 1.2}, {40, 0, 0}, {0, 40, 0}},
                             {noiseTexture({0.3, 0.6, 0.7}, {0.9, 0.8, 0.7}, 0.3), 0}});
    std::vector<Camera> rig;
    for (int k = 0; k < 9; ++k) {
        const Vec3d at(0.1 * (k % 3 - 1), 0.1 * (k / 3 - 1), 0);
        for (const YawPitchRoll& a : {YawPitchRoll{40.0 * k, 90, 0}, {-30.0 * k, -90, 180}}) {
            rig.push_back(makeCamera(cameraSettings(40, 40), "v" + std::to_string(rig.size()), at,
                                     worldFromCameraFromMpeg(a)));
        }
    }
    const LightField lf = synthLightField(scene, rig);
    for (const YawPitchRoll& a :
         {YawPitchRoll{0, 90, 0}, {135, 90, 180}, {0, -90, 0}, {-60, -90, 180}}) {
        const Camera view = perspectiveView(cameraSettings(40, 40, 80), {0.02, -0.03, 0.01}, a);
        const Film film = renderAuto(method, lf, view);
        ASSERT_TRUE(filmIsSane(film, rayWeightBound(method, lf)));
        expectMatchesTruth(method, film, truthOf(scene, view),
                           "pitch " + std::to_string(a.pitch_deg), toleranceOf(method));
    }
}

// fx ≠ fy and principal points off the image centre, on inputs and view: projection round trip
// within 1e-9 px, the JSON round trip exact, the render within the usual tolerances.
TEST_P(BothRenderers, AnisotropicFocalAndOffCentrePrincipalPoint) {
    const std::string method = GetParam();
    const SynthScene scene = planeAndPanel();
    std::vector<Camera> rig = frontRig(cameraSettings(40, 32));
    for (Camera& c : rig) c.fx = 16, c.fy = 22, c.cx = 14.3, c.cy = 19.6;
    Camera view = perspectiveView(cameraSettings(44, 36), {0.02, 0.03, -0.01}, {4, -3, 0});
    view.fx = 40, view.fy = 50, view.cx = 25.1, view.cy = 13.7;
    for (const Camera& c : {rig[0], view}) {
        for (int y = 0; y < c.height; y += 3) {
            for (int x = 0; x < c.width; x += 3) {
                const Vec2d px(x + 0.5, y + 0.5);
                const auto back = c.project(c.unproject(px, 1.7));
                ASSERT_TRUE(back.has_value());
                EXPECT_LE((back->pixel - px).norm(), 1e-9);
            }
        }
        CameraList list;
        CameraEntry entry;
        entry.camera = c;
        list.cameras.push_back(entry);
        const Camera read = parseCameraList(cameraListText(list), "k.json").cameras[0].camera;
        EXPECT_EQ(read.fx, c.fx);
        EXPECT_EQ(read.fy, c.fy);
        EXPECT_EQ(read.cx, c.cx);
        EXPECT_EQ(read.cy, c.cy);
    }
    const LightField lf = synthLightField(scene, rig);
    const Film film = renderAuto(method, lf, view);
    ASSERT_TRUE(filmIsSane(film, rayWeightBound(method, lf)));
    expectMatchesTruth(method, film, truthOf(scene, view), "anisotropic", toleranceOf(method));
}

// A full-sphere camera sees every direction, the poles and the ±180° seam included, in exactly
// one column (u in [0, W)) and a row inside the image; pixels on the seam columns and pole rows
// round-trip within 1e-9 px.
TEST(HardCases, EquirectangularSeesEveryDirectionOnce) {
    const Camera cam = fullSphere(64, 32, Vec3d::Zero(), 30);
    std::vector<Vec3d> directions{Vec3d::UnitX(), -Vec3d::UnitX(), Vec3d::UnitY(), -Vec3d::UnitY(),
                                  Vec3d::UnitZ(), -Vec3d::UnitZ(), -cam.axis()};
    std::mt19937 rng(9);
    std::normal_distribution<double> n(0, 1);
    for (int i = 0; i < 2000; ++i) directions.emplace_back(n(rng), n(rng), n(rng));
    for (const Vec3d& d : directions) {
        EXPECT_TRUE(cam.seesDirection(d.normalized())) << d.transpose();
        const auto px = cam.projectCamera(cam.R_wc.transpose() * d);
        ASSERT_TRUE(px.has_value());
        EXPECT_GE(px->x(), 0.0);
        EXPECT_LT(px->x(), 64.0);
    }
    for (int y : {0, 1, 30, 31}) {
        for (int x : {0, 1, 31, 32, 62, 63}) {
            const Vec2d px(x + 0.5, y + 0.5);
            const auto back = cam.project(cam.unproject(px, 3.0));
            ASSERT_TRUE(back.has_value()) << x << "," << y;
            EXPECT_LE((back->pixel - px).norm(), 1e-9) << x << "," << y;
        }
    }
}

// An equirectangular view of a closed box room from equirectangular inputs: the interior pixels
// of the seam columns and the pole rows are covered and correct like the rest of the image
// (depth within 1e-3 (ray) or 2e-2 (warp) relative on 95 % of them).
TEST_P(BothRenderers, EquirectangularSeamAndPoles) {
    const std::string method = GetParam();
    SynthScene scene;
    scene.objects.push_back({"room",
                             Box{Vec3d(-3.5, -3, -1.5), Vec3d(4.5, 3.5, 2)},
                             {noiseTexture({0.7, 0.6, 0.4}, {0.2, 0.3, 0.5}, 0.4), 0}});
    std::vector<Camera> rig;
    for (int k = 0; k < 6; ++k) {
        Vec3d at = Vec3d::Zero();
        at[k / 2] = k % 2 ? -0.1 : 0.1;
        rig.push_back(fullSphere(64, 32, at, 0, "v" + std::to_string(k)));
    }
    const LightField lf = synthLightField(scene, rig);
    const double tolerance = method == "ray" ? 1e-3 : 2e-2;
    for (const double yaw : {0.0, 180.0}) {
        const Camera view = fullSphere(64, 32, {0.02, -0.015, 0.01}, yaw);
        const Film film = renderAuto(method, lf, view);
        ASSERT_TRUE(filmIsSane(film, rayWeightBound(method, lf)));
        const Truth truth = truthOf(scene, view);
        std::size_t border = 0, border_ok = 0;
        for (int y = 0; y < view.height; ++y) {
            for (int x = 0; x < view.width; ++x) {
                if (x != 0 && x != view.width - 1 && y != 0 && y != view.height - 1) continue;
                const std::size_t p = std::size_t(y) * view.width + x;
                if (!interior(truth.depth, p)) continue;
                ++border;
                border_ok +=
                    !film.holes[p] && std::abs(film.depth.pixels[p] - truth.depth.pixels[p]) <=
                                          tolerance * truth.depth.pixels[p];
            }
        }
        EXPECT_GE(border, std::size_t(100)) << method << " yaw " << yaw;
        EXPECT_GE(double(border_ok), 0.95 * double(border)) << method << " yaw " << yaw;
        const Tolerance tol{tolerance, 0.95, 0.02, method == "ray" ? 30.0 : 26.0};
        expectMatchesTruth(method, film, truth, "equirectangular", tol);
    }
}

// A panorama covering part of the longitudes, anywhere: [0, 180], [90, 270], [−270, −90],
// [170, 190] across ±180°, [1000, 1100]. Every pixel's direction projects back onto that pixel,
// and the disk window faces the image's centre direction.
TEST(CameraProjection, PartialPanoramasAnywhereRoundTripAndFaceTheirCentre) {
    for (const auto& [from, to] : std::vector<std::pair<double, double>>{
             {0, 180}, {90, 270}, {-270, -90}, {170, 190}, {1000, 1100}, {-90, 90}}) {
        Camera cam = equirect(72, 36);
        cam.R_wc = worldFromCameraFromMpeg({20, -10, 5});
        cam.hor_min_deg = from, cam.hor_max_deg = to;
        cam.ver_min_deg = -90, cam.ver_max_deg = 60;
        const std::string range = std::to_string(from) + ", " + std::to_string(to);
        for (int y = 0; y < cam.height; ++y) {
            for (int x = 0; x < cam.width; ++x) {
                const Vec2d px(x + 0.5, y + 0.5);
                const auto back = cam.projectCamera(cam.directionCamera(px));
                ASSERT_TRUE(back.has_value()) << range;
                ASSERT_NEAR((*back - px).norm(), 0.0, 1e-9) << range << " at " << x << "," << y;
            }
        }
        const Vec3d centre = cam.rayDirection({cam.width / 2.0, cam.height / 2.0});
        EXPECT_NEAR((cam.windowAxis() - centre).norm(), 0.0, 1e-12) << range;
    }
}

// Four hemispheres side by side, rendered into a hemisphere at their centre, with the inputs' and
// the view's longitudes written as [0, 180], [90, 270] or [−270, −90] (the same images turned):
// as whole as the same images written as [−90, 90] and turned by the camera's yaw.
TEST_P(BothRenderers, PartialPanoramasRenderWhereverTheirLongitudesLie) {
    const std::string method = GetParam();
    SynthScene scene;
    scene.objects.push_back({"room",
                             Box{Vec3d(-3.5, -3, -1.5), Vec3d(4.5, 3.5, 2)},
                             {noiseTexture({0.7, 0.6, 0.4}, {0.2, 0.3, 0.5}, 0.4), 0}});
    // A hemisphere looking toward `yaw` + the middle of [from, to].
    const auto hemisphere = [](const Vec3d& at, double from, double to, double yaw,
                               const std::string& name) {
        Camera cam = fullSphere(48, 48, at, yaw, name);
        cam.hor_min_deg = from, cam.hor_max_deg = to;
        return cam;
    };
    for (const auto& [from, yaw] :
         std::vector<std::pair<double, double>>{{-90, 90}, {0, 0}, {90, -90}, {-270, 270}}) {
        std::vector<Camera> rig;
        for (int k = 0; k < 4; ++k) {
            const Vec3d at(0, 0.06 * (k % 2 ? 1 : -1), 0.06 * (k / 2 ? 1 : -1));
            rig.push_back(hemisphere(at, from, from + 180, yaw, "v" + std::to_string(k)));
        }
        const LightField lf = synthLightField(scene, rig, 1);
        const Camera view = hemisphere({0, 0.01, -0.005}, from, from + 180, yaw, "view");
        const Film film = renderAuto(method, lf, view);
        ASSERT_TRUE(filmIsSane(film, rayWeightBound(method, lf)));
        const Truth truth = truthOf(scene, view);
        const Tolerance tol{method == "ray" ? 1e-3 : 2e-2, 0.95, 0.02,
                            method == "ray" ? 30.0 : 26.0};
        expectMatchesTruth(method, film, truth, "[" + std::to_string(from) + ", +180]", tol);
    }
}

}  // namespace
}  // namespace odibr
