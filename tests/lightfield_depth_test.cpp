// Depth as the light field loader reads it and the renderers use it: 0.1 m to 1 km in float
// and 16-bit inverse depth, and values no depth may hold (NaN, ±Inf, negative, denormal, huge)
// in files and in memory.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "hard_case_support.h"
#include "odibr/camera_json.h"
#include "odibr/depth_codec.h"
#include "odibr/image_io.h"
#include "odibr/lightfield.h"

namespace odibr {
namespace {

namespace fs = std::filesystem;
using namespace test;

constexpr double kNear = 0.1, kFar = 1000;

// A ball 0.11 m ahead of the rig, a box at 10 m and a sky at 1 km.
SynthScene deepRange() {
    SynthScene scene;
    scene.objects.push_back({"ball",
                             Sphere{Vec3d(0.16, 0, 0), 0.05},
                             {noiseTexture({0.9, 0.3, 0.3}, {0.9, 0.9, 0.6}, 0.01), 0}});
    scene.objects.push_back({"box",
                             Box{Vec3d(10, -6, -4), Vec3d(11, -1, 4)},
                             {noiseTexture({0.3, 0.3, 0.8}, {0.9, 0.9, 0.6}, 0.5), 0}});
    scene.objects.push_back({"sky",
                             Sphere{Vec3d::Zero(), kFar},
                             {noiseTexture({0.25, 0.4, 0.8}, {0.9, 0.9, 0.8}, 150), 0}});
    return scene;
}

// Half of one 16-bit inverse-depth step at depth z (the larger side).
double halfStep16(double z) {
    const double step = (1 / kNear - 1 / kFar) / 65535.0;
    return 1 / (1 / z - 0.5 * step) - z;
}

// The deep light field written twice: float EXR depth and 16-bit PNG inverse depth over
// Depth_range [0.1, 1000].
struct DeepLightFields {
    ScratchDir dir{"deep"};
    std::vector<Camera> rig = frontRig(cameraSettings(48, 48), 0.02);
    fs::path exr_json, png_json;

    DeepLightFields() {
        writeSyntheticViews(deepRange(), rig, 2, dir.path(), "deep");
        exr_json = dir / "cameras.json";
        CameraList list = readCameraList(exr_json);
        for (CameraEntry& entry : list.cameras) {
            std::size_t invalid = 0;
            const Image z = loadDepth(dir / entry.depth_file, entry, invalid);
            Image levels(z.width, z.height, 1);
            for (std::size_t p = 0; p < z.pixels.size(); ++p) {
                levels.pixels[p] =
                    float(quantizeDepth(z.pixels[p], 16, kNear, kFar, DepthQuantization::Inverse)) /
                    65535.0f;
            }
            entry.depth_file = entry.camera.name + "_depth16.png";
            writeImageFile(dir / entry.depth_file, levels, SampleType::Uint16);
            entry.bit_depth_depth = 16;
            entry.camera.depth_near = kNear;
            entry.camera.depth_far = kFar;
        }
        png_json = dir / "cameras16.json";
        writeCameraList(png_json, list);
    }
};

// Loading: float depth is exact, 16-bit inverse depth within half a step (+1e-6 relative);
// that step is 1.5e-5 relative at 0.1 m and 15 % at 1 km.
TEST(HardCases, DepthRangeDecodesWithinHalfAStep) {
    const DeepLightFields fields;
    const LightField exr = loadLightField(fields.exr_json), png = loadLightField(fields.png_json);
    double nearest = kFar, farthest = 0;
    for (std::size_t i = 0; i < fields.rig.size(); ++i) {
        Image color, truth;
        renderView(deepRange(), fields.rig[i], 1, color, truth);
        for (std::size_t p = 0; p < truth.pixels.size(); ++p) {
            const double t = truth.pixels[p];
            ASSERT_GT(t, kNear);
            nearest = std::min(nearest, t), farthest = std::max(farthest, t);
            ASSERT_EQ(exr.views[i].depth.pixels[p], truth.pixels[p]);
            ASSERT_LE(std::abs(png.views[i].depth.pixels[p] - t), halfStep16(t) + 1e-6 * t)
                << "pixel " << p << " depth " << t;
        }
    }
    EXPECT_LT(nearest, 0.12);
    EXPECT_GT(farthest, 950.0);
    EXPECT_NEAR(halfStep16(1000) / 1000, 0.0825, 0.001);
}

// Rendering both files: depth within the renderer's tolerance (float), plus two 16-bit steps
// (16-bit), on 98 % of covered pixels; at most 2 % holes; every band of the range is seen.
TEST_P(BothRenderers, DepthRangeTenCentimetresToOneKilometre) {
    const std::string method = GetParam();
    const DeepLightFields fields;
    const Camera view = perspectiveView(cameraSettings(48, 48), {0.005, -0.004, 0.003}, {});
    const Truth truth = truthOf(deepRange(), view);
    std::size_t near_pixels = 0, far_pixels = 0;
    for (float z : truth.depth.pixels) near_pixels += z<0.3f, far_pixels += z> 500.0f;
    ASSERT_GT(near_pixels, 50u);
    ASSERT_GT(far_pixels, 500u);
    const double base = method == "ray" ? 1e-3 : 1e-2;
    for (const bool sixteen_bit : {false, true}) {
        const LightField lf = loadLightField(sixteen_bit ? fields.png_json : fields.exr_json);
        const Film film = renderAuto(method, lf, view);
        ASSERT_TRUE(filmIsSane(film, rayWeightBound(method, lf)));
        const DepthAgreement a = depthAgreement(film, truth.depth, [&](std::size_t p) {
            const double t = truth.depth.pixels[p];
            return base + (sixteen_bit ? 4 * halfStep16(t) / t : 0.0) +
                   (method == "warp" ? neighbourChange(truth.depth, p) : 0.0);
        });
        const std::string label = method + (sixteen_bit ? " 16-bit" : " float");
        EXPECT_GE(a.fraction(), 0.98) << label << ": " << a;
        EXPECT_GE(a.coverage(), 0.98) << label << ": " << a;
    }
}

// Values no depth map may hold as geometry, and where they go in a W × H map.
const std::vector<float> kBadDepths = {std::numeric_limits<float>::quiet_NaN(),
                                       std::numeric_limits<float>::infinity(),
                                       -std::numeric_limits<float>::infinity(),
                                       -1.0f,
                                       -0.0f,
                                       1e-30f,
                                       3e38f};

// Poisons corners, a row, a column, a block and scattered pixels of a depth map; returns how
// many pixels it changed.
std::size_t poisonDepth(Image& depth, unsigned seed) {
    std::vector<std::uint8_t> hit(depth.pixels.size(), 0);
    const int w = depth.width, h = depth.height;
    const auto mark = [&](int x, int y) { hit[std::size_t(y) * w + x] = 1; };
    mark(0, 0), mark(w - 1, h - 1), mark(w - 1, 0), mark(0, h - 1);
    for (int x = 0; x < w; ++x) mark(x, h / 3);
    for (int y = 0; y < h; ++y) mark(w / 4, y);
    for (int y = h / 2; y < h / 2 + 3; ++y) {
        for (int x = w / 2; x < w / 2 + 3; ++x) mark(x, y);
    }
    std::mt19937 rng(seed);
    for (int k = 0; k < int(depth.pixels.size()) / 20; ++k) mark(int(rng() % w), int(rng() % h));
    std::size_t count = 0;
    for (std::size_t p = 0; p < hit.size(); ++p) {
        if (hit[p]) depth.pixels[p] = kBadDepths[(p + seed) % kBadDepths.size()], ++count;
    }
    return count;
}

// Float EXR depth holding NaN, ±Inf, negative, −0, denormal and absurdly large values: every
// such pixel loads as invalid (0) and is counted; the others load unchanged.
TEST(HardCases, NonFiniteDepthFilesLoadAsHoles) {
    const ScratchDir dir("nonfinite");
    const std::vector<Camera> rig = frontRig(cameraSettings(32, 32));
    writeSyntheticViews(planeAndBall(), rig, 1, dir.path(), "nonfinite");
    const LightField clean = loadLightField(dir.path());
    const CameraList list = readCameraList(dir / "cameras.json");
    std::vector<std::size_t> poisoned;
    for (std::size_t i = 0; i < list.cameras.size(); ++i) {
        Image depth = clean.views[i].depth;
        poisoned.push_back(poisonDepth(depth, unsigned(i)));
        writeImageFile(dir / list.cameras[i].depth_file, depth, SampleType::Float);
    }
    const LightField lf = loadLightField(dir.path());
    for (std::size_t i = 0; i < lf.views.size(); ++i) {
        Image expected = clean.views[i].depth;
        EXPECT_EQ(poisonDepth(expected, unsigned(i)), poisoned[i]);
        EXPECT_EQ(lf.views[i].invalid_depth, clean.views[i].invalid_depth + poisoned[i]);
        for (std::size_t p = 0; p < expected.pixels.size(); ++p) {
            const float want = isValidDepth(expected.pixels[p]) ? expected.pixels[p] : 0.0f;
            ASSERT_EQ(lf.views[i].depth.pixels[p], want) << i << " pixel " << p;
        }
    }
}

// The same values straight in memory (no loader to clean them): no surfel or splat comes from
// them, the films stay finite, and the other cameras fill in within the usual tolerances.
TEST_P(BothRenderers, NonFiniteDepthAnywhere) {
    const std::string method = GetParam();
    const SynthScene scene = planeAndPanel();
    LightField lf = synthLightField(scene, frontRig(cameraSettings(40, 40)));
    for (std::size_t i = 0; i < lf.views.size(); ++i) {
        lf.views[i].invalid_depth += poisonDepth(lf.views[i].depth, unsigned(i));
    }
    for (const Camera& view :
         {lf.views[4].camera(),
          perspectiveView(cameraSettings(40, 40, 80), {0.03, -0.02, 0.01}, {7, 4, 2})}) {
        const Film film = renderAuto(method, lf, view);
        ASSERT_TRUE(filmIsSane(film, rayWeightBound(method, lf)));
        // Every input misses a row, a column and 5 % of its pixels; a surfel beside a missing
        // neighbour faces its camera instead of lying in the surface.
        Tolerance tol = toleranceOf(method);
        tol.depth = std::max(tol.depth, 2e-2);
        tol.psnr -= 4;
        expectMatchesTruth(method, film, truthOf(scene, view), "poisoned depth", tol);
    }
}

}  // namespace
}  // namespace odibr
