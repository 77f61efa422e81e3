// Cubemap output of `odibr render`: the six faces of a view are named after it and turn with
// it, tile the sphere, and resampled into the view's equirectangular image agree with the
// equirectangular render of the same view, which itself agrees with the exact truth.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include "odibr/camera_convert.h"
#include "odibr/cube_faces.h"
#include "odibr/image_io.h"
#include "odibr/lightfield.h"
#include "odibr/metrics.h"
#include "odibr/rig.h"
#include "odibr/synth.h"
#include "test_support.h"

namespace odibr {
namespace {

namespace fs = std::filesystem;

constexpr int kErpWidth = 128, kErpHeight = 64;
const char* const kFaceNames[6] = {"pano_px", "pano_nx", "pano_py",
                                   "pano_ny", "pano_pz", "pano_nz"};

// A 128 × 64 360° view inside the room, off the rig centre and turned (yaw 30°, pitch 15°).
Camera panorama() {
    CameraSettings settings;
    settings.projection = Projection::Equirectangular;
    settings.width = kErpWidth;
    settings.height = kErpHeight;
    return makeCamera(settings, "pano", Vec3d(0.02, -0.01, 0.01),
                      worldFromCameraFromMpeg({30, 15, 0}));
}

// Colour of a face at a continuous pixel, bilinear with the border clamped.
Vec3d bilinear(const Image& image, const Vec2d& px) {
    const double fx = std::clamp(px.x() - 0.5, 0.0, image.width - 1.0);
    const double fy = std::clamp(px.y() - 0.5, 0.0, image.height - 1.0);
    const int x0 = int(fx), y0 = int(fy);
    const int x1 = std::min(x0 + 1, image.width - 1), y1 = std::min(y0 + 1, image.height - 1);
    const double ax = fx - x0, ay = fy - y0;
    Vec3d v;
    for (int c = 0; c < 3; ++c) {
        v[c] = (1 - ay) * ((1 - ax) * image.at(x0, y0, c) + ax * image.at(x1, y0, c)) +
               ay * ((1 - ax) * image.at(x0, y1, c) + ax * image.at(x1, y1, c));
    }
    return v;
}

// The face whose axis is nearest to a world direction: the one the direction falls on.
std::size_t faceOf(const std::vector<View>& faces, const Vec3d& direction) {
    std::size_t best = 0;
    for (std::size_t f = 1; f < faces.size(); ++f) {
        if (direction.dot(faces[f].camera().axis()) > direction.dot(faces[best].camera().axis()))
            best = f;
    }
    return best;
}

class CubemapRender : public ::testing::Test {
  protected:
    // A synthetic room seen by an outward icosphere rig, and one view rendered both ways.
    static void SetUpTestSuite() {
        s_dir = new test::ScratchDir("cubemap");
        CameraSettings settings;
        settings.width = settings.height = 64;
        settings.fov_deg = 100;
        const std::vector<Camera> rig =
            makeRig(parseRigSpec("icosphere:2:0.3"), settings, Vec3d::Zero());
        (void)writeSyntheticLightField(makeScene("room"), rig, {}, 2, *s_dir / "lf");
        CameraList views;
        views.cameras.push_back({});
        views.cameras.back().camera = panorama();
        writeCameraList(*s_dir / "views.json", views);
        const std::string render =
            "render " + (*s_dir / "lf").string() + " --views " + (*s_dir / "views.json").string();
        const auto erp = test::runOdibr(render + " --out " + (*s_dir / "erp").string());
        ASSERT_EQ(erp.exit_code, 0) << erp.err;
        const auto cube = test::runOdibr(render + " --cubemap --out " + (*s_dir / "cube").string());
        ASSERT_EQ(cube.exit_code, 0) << cube.err;
    }
    static void TearDownTestSuite() {
        delete s_dir;
        s_dir = nullptr;
    }
    static LightField rendered(const std::string& name) { return loadLightField(*s_dir / name); }

  private:
    static test::ScratchDir* s_dir;
};
test::ScratchDir* CubemapRender::s_dir = nullptr;

TEST_F(CubemapRender, FacesAreNamedAfterTheViewAndTurnWithIt) {
    const LightField cube = rendered("cube");
    ASSERT_EQ(cube.views.size(), 6u);
    const Camera pano = panorama();
    // The view's forward, left and up: longitude 0, +90° and latitude +90° of its image.
    const Vec3d forward = pano.rayDirection({kErpWidth / 2.0, kErpHeight / 2.0});
    const Vec3d left = pano.rayDirection({kErpWidth / 4.0, kErpHeight / 2.0});
    const Vec3d up = pano.rayDirection({kErpWidth / 2.0, 0.0});
    const Vec3d axes[6] = {forward, -forward, left, -left, up, -up};
    for (int f = 0; f < 6; ++f) {
        const Camera& c = cube.views[f].camera();
        EXPECT_EQ(c.name, kFaceNames[f]);
        EXPECT_EQ(c.projection, Projection::Perspective);
        EXPECT_EQ(c.width, kErpWidth / 4);
        EXPECT_EQ(c.height, kErpWidth / 4);
        EXPECT_NEAR(c.fx, kErpWidth / 8.0, 1e-9);
        EXPECT_LT((c.C - pano.C).norm(), 1e-12);
        EXPECT_LT((c.axis() - axes[f]).norm(), 1e-9) << c.name;
    }
    // The front face keeps the view's image up.
    EXPECT_LT((-cube.views[0].camera().R_wc.col(1) - up).norm(), 1e-9);
}

TEST_F(CubemapRender, FacesTileTheSphere) {
    const LightField cube = rendered("cube");
    std::mt19937_64 rng(5);
    std::normal_distribution<double> n;
    const Vec3d centre = panorama().C;
    for (int i = 0; i < 20000; ++i) {
        const Vec3d d = Vec3d(n(rng), n(rng), n(rng)).normalized();
        const Camera& face = cube.views[faceOf(cube.views, d)].camera();
        ASSERT_TRUE(face.project(centre + d).has_value()) << face.name;
    }
}

TEST_F(CubemapRender, FacesResampledMatchTheEquirectangularRender) {
    const LightField cube = rendered("cube"), erp_lf = rendered("erp");
    const View& erp = erp_lf.views.at(0);
    const Camera& pano = erp.camera();
    Image resampled(kErpWidth, kErpHeight, 3);
    std::vector<std::uint8_t> excluded(resampled.pixelCount(), 0);
    std::vector<double> depth_errors;
    std::size_t erp_holes = 0, face_holes = 0;
    for (int y = 0; y < kErpHeight; ++y) {
        for (int x = 0; x < kErpWidth; ++x) {
            const Vec3d d = pano.rayDirection({x + 0.5, y + 0.5});
            const View& face = cube.views[faceOf(cube.views, d)];
            const auto hit = face.camera().project(pano.C + d);
            ASSERT_TRUE(hit.has_value());
            const Vec3d rgb = bilinear(face.color, hit->pixel);
            for (int c = 0; c < 3; ++c) resampled.at(x, y, c) = float(rgb[c]);
            const int fx = std::min(int(hit->pixel.x()), face.camera().width - 1);
            const int fy = std::min(int(hit->pixel.y()), face.camera().height - 1);
            // Planar depth on the face, distance in the view.
            const double distance = face.depth.at(fx, fy) / d.dot(face.camera().axis());
            const double expected = erp.depth.at(x, y);
            erp_holes += expected <= 0;
            face_holes += distance <= 0;
            const std::size_t p = std::size_t(y) * kErpWidth + x;
            excluded[p] = expected <= 0 || distance <= 0;
            if (!excluded[p]) depth_errors.push_back(std::abs(distance - expected) / expected);
        }
    }
    const double pixels = double(resampled.pixelCount());
    EXPECT_LT(erp_holes / pixels, 0.02);
    EXPECT_NEAR(face_holes / pixels, erp_holes / pixels, 0.01);
    EXPECT_GE(psnr8(srgbEncoded(resampled), srgbEncoded(erp.color), excluded), 27.0);
    ASSERT_FALSE(depth_errors.empty());
    std::nth_element(depth_errors.begin(), depth_errors.begin() + depth_errors.size() / 2,
                     depth_errors.end());
    EXPECT_LT(depth_errors[depth_errors.size() / 2], 0.02);
}

TEST_F(CubemapRender, EquirectangularRenderMatchesTheTruth) {
    const LightField erp_lf = rendered("erp");
    const View& erp = erp_lf.views.at(0);
    Image color, depth;
    renderView(makeScene("room"), panorama(), 2, color, depth);
    std::vector<std::uint8_t> excluded(color.pixelCount(), 0);
    std::vector<double> depth_errors;
    for (std::size_t p = 0; p < excluded.size(); ++p) {
        excluded[p] = erp.depth.pixels[p] <= 0;
        if (!excluded[p]) {
            depth_errors.push_back(std::abs(erp.depth.pixels[p] - depth.pixels[p]) /
                                   depth.pixels[p]);
        }
    }
    EXPECT_GE(psnr8(srgbEncoded(erp.color), srgbEncoded(color), excluded), 27.0);
    ASSERT_FALSE(depth_errors.empty());
    std::nth_element(depth_errors.begin(), depth_errors.begin() + depth_errors.size() / 2,
                     depth_errors.end());
    EXPECT_LT(depth_errors[depth_errors.size() / 2], 0.001);
}

}  // namespace
}  // namespace odibr
