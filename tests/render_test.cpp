// Both renderers against exact truth: identities, analytic scenes, the path-traced classroom,
// determinism and the conservativeness of camera culling.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <random>

#include "odibr/camera_convert.h"
#include "odibr/image_io.h"
#include "odibr/lightfield.h"
#include "odibr/metrics.h"
#include "odibr/rig.h"
#include "odibr/synth.h"
#include "ray/ray_renderer.h"
#include "test_support.h"
#include "warp/forward_warper.h"

namespace odibr {
namespace {

using test::synthLightField;

const std::filesystem::path kSample =
    std::filesystem::path(ODIBR_SOURCE_DIR) / "data" / "classroom_front";

BlendSettings autoBlend(const LightField& lf, const std::vector<Camera>& views,
                        Falloff falloff = Falloff::Gaussian) {
    BlendSettings blend;
    blend.window.falloff = falloff;
    blend.window.radius = chooseAutoRadius(lf.cameras(), views, falloff).radius;
    return blend;
}

double psnrAgainst(const Film& film, const Image& linear_reference) {
    return psnr8(srgbEncoded(film.rgb), srgbEncoded(linear_reference), film.holes);
}

// Largest |depth − truth| / truth over the pixels both have.
double maxRelativeDepthError(const Film& film, const Image& truth) {
    double worst = 0;
    for (std::size_t p = 0; p < film.holes.size(); ++p) {
        if (film.holes[p] || truth.pixels[p] == 0) continue;
        const double e = std::abs(double(film.depth.pixels[p]) - truth.pixels[p]) / truth.pixels[p];
        worst = std::max(worst, e);
    }
    return worst;
}

class IdentityTest : public ::testing::TestWithParam<std::string> {};

// An input camera's own pose, rendered from that camera alone, gives the camera back.
TEST_P(IdentityTest, InputPoseFromThatInputAloneReproducesIt) {
    const LightField lf = loadLightField(kSample, {"v001"});
    const View& input = lf.views.front();
    const auto renderer = test::rendererFor(GetParam(), lf, autoBlend(lf, {input.camera()}));
    const Film film = renderer->render(input.camera());
    EXPECT_EQ(film.holeFraction(), 0.0);
    EXPECT_GE(psnrAgainst(film, input.color), 45.0);
    EXPECT_LE(maxRelativeDepthError(film, input.depth), 1e-4);
}

INSTANTIATE_TEST_SUITE_P(Renderers, IdentityTest, ::testing::Values("ray", "warp"));

// A textured plane and a sphere, known exactly: the ray renderer's surfel hits lie on the
// true surfaces.
TEST(RayRenderer, HitsAnalyticSurfacesWithinOneTenThousandth) {
    SynthScene scene;
    Texture checker{Texture::Pattern::Checker, Vec3d(0.8, 0.7, 0.2), Vec3d(0.1, 0.2, 0.6), 0.15};
    scene.objects.push_back(
        {"plane", Quad{Vec3d(2.5, -3, -3), Vec3d(0, 6, 0), Vec3d(-1, 0, 6)}, {checker, 0}});
    Texture noise{Texture::Pattern::Noise, Vec3d(0.9, 0.3, 0.3),
                  Vec3d(0.2, 0.8, 0.4),    0.1,
                  Vec3d::UnitX(),          3};
    scene.objects.push_back({"sphere", Sphere{Vec3d(1.6, 0.3, -0.1), 0.35}, {noise, 0}});

    CameraSettings settings;
    settings.width = settings.height = 256;
    settings.fov_deg = 100;
    const LightField lf =
        synthLightField(scene, makeRig(parseRigSpec("icosphere:1:0.1"), settings), 1);
    Camera view =
        makeCamera(settings, "view", Vec3d(0.02, -0.03, 0.01), worldFromCameraFromMpeg({8, 4, 0}));
    const Film film = test::rendererFor("ray", lf, autoBlend(lf, {view}))->render(view);

    Image color, truth;
    renderView(scene, view, 1, color, truth);
    std::size_t covered = 0, close = 0;
    for (std::size_t p = 0; p < film.holes.size(); ++p) {
        if (film.holes[p] || truth.pixels[p] == 0) continue;
        ++covered;
        const bool ok = std::abs(film.depth.pixels[p] - truth.pixels[p]) <= 1e-4 * truth.pixels[p];
        close += ok;
    }
    EXPECT_GT(covered, film.holes.size() * 9 / 10);
    EXPECT_GE(double(close) / double(covered), 0.99) << close << " of " << covered;
}

// The forward warper and the ray renderer on the plane scene: both reproduce a virtual view.
TEST(Renderers, SyntheticPlaneViewAbove40dB) {
    const SynthScene scene = makeScene("plane");
    CameraSettings settings;
    settings.width = settings.height = 96;
    settings.fov_deg = 90;
    const LightField lf =
        synthLightField(scene, makeRig(parseRigSpec("icosphere:1:0.2"), settings), 3);
    const Camera view = makeCamera(settings, "view", Vec3d(0.05, 0.05, -0.03),
                                   worldFromCameraFromMpeg({10, -5, 3}));
    Image truth_color, truth_depth;
    renderView(scene, view, 3, truth_color, truth_depth);
    for (const std::string method : {"ray", "warp"}) {
        const auto renderer = test::rendererFor(method, lf, autoBlend(lf, {view}));
        const Film film = renderer->render(view);
        EXPECT_GE(psnrAgainst(film, truth_color), 40.0) << method;
        EXPECT_LT(film.holeFraction(), 0.01) << method;
    }
}

// A 360° input looks every way: its disk window faces every ray, so from that camera alone its
// own pose comes back whole (no hemisphere behind it lost), and a view beside it is covered.
TEST(Renderers, EquirectangularInputsCoverEveryDirection) {
    const SynthScene scene = makeScene("room");
    CameraSettings settings;
    settings.projection = Projection::Equirectangular;
    settings.width = 96;
    settings.height = 48;
    const LightField lf =
        synthLightField(scene, makeRig(parseRigSpec("icosphere:1:0.2"), settings), 2);
    const Camera& own = lf.views.front().camera();
    Camera beside = own;
    beside.C += Vec3d(0.03, -0.02, 0.01);
    Image truth_color, truth_depth;
    renderView(scene, beside, 2, truth_color, truth_depth);
    for (const std::string method : {"ray", "warp"}) {
        LightField one;
        one.views.push_back(lf.views.front());
        BlendSettings blend = autoBlend(one, {own});
        // Anti-aliasing would re-filter the input's edges.
        const std::unique_ptr<Renderer> renderer = test::rendererFor(method, one, blend, {}, 1);
        const Film identity = renderer->render(own);
        EXPECT_LT(identity.holeFraction(), 1e-3) << method;
        EXPECT_GE(psnrAgainst(identity, one.views.front().color), 45.0) << method;
        // From all inputs, a view beside the first: every direction has a camera.
        const auto all = test::rendererFor(method, lf, autoBlend(lf, {beside}));
        const Film film = all->render(beside);
        EXPECT_LT(film.holeFraction(), 0.01) << method;
        EXPECT_GE(psnrAgainst(film, truth_color), 25.0) << method;
    }
}

// The path-traced classroom: every gt view, both renderers, default settings.
TEST(Renderers, ClassroomGroundTruthViews) {
    ODIBR_REQUIRE_SHARED(dir, "classroom_ico42_256");
    const LightField lf = loadLightField(dir);
    const LightField gt = loadLightField(dir / "gt");
    const BlendSettings blend = autoBlend(lf, gt.cameras());
    double psnr[2] = {0, 0}, holes[2] = {0, 0};
    const char* methods[2] = {"warp", "ray"};
    for (int m = 0; m < 2; ++m) {
        const auto renderer = test::rendererFor(methods[m], lf, blend);
        for (const View& v : gt.views) {
            const Film film = renderer->render(v.camera());
            const double p = psnrAgainst(film, v.color);
            std::printf("%-5s %-26s psnr_valid %.3f  holes %.4f %%\n", methods[m],
                        v.camera().name.c_str(), p, 100 * film.holeFraction());
            psnr[m] += p / gt.views.size();
            holes[m] += film.holeFraction() / gt.views.size();
        }
    }
    std::printf("mean psnr_valid: warp %.3f, ray %.3f dB; holes: warp %.4f %%, ray %.4f %%\n",
                psnr[0], psnr[1], 100 * holes[0], 100 * holes[1]);
    EXPECT_GE(psnr[0], 37.1);
    EXPECT_GE(psnr[1], 39.1);
    EXPECT_GE(psnr[1], psnr[0] + 0.5);
    EXPECT_LE(holes[1], holes[0]);
}

// Output does not depend on the number of threads.
TEST(Renderers, ByteIdenticalForAnyThreadCount) {
    const LightField lf = loadLightField(kSample);
    const LightField gt = loadLightField(kSample / "gt", {"C1_yawm20_pitch15"});
    const Camera& view = gt.views.front().camera();
    for (const std::string method : {"ray", "warp"}) {
        std::vector<Film> films;
        for (const int threads : {1, 2, 5}) {
            const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
            const auto renderer = test::rendererFor(method, lf, autoBlend(lf, {view}));
            films.push_back(renderer->render(view));
        }
        for (std::size_t k = 1; k < films.size(); ++k) {
            EXPECT_EQ(films[k].rgb.pixels, films[0].rgb.pixels) << method;
            EXPECT_EQ(films[k].depth.pixels, films[0].depth.pixels) << method;
            EXPECT_EQ(films[k].holes, films[0].holes) << method;
        }
    }
}

// Culling never drops a camera that some ray of the view can look through.
TEST(CameraCulling, ConservativeForViewsAndTiles) {
    const LightField lf = loadLightField(kSample);
    const std::vector<Camera> cameras = lf.cameras();
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> offset(-0.3, 0.3), yaw(-180, 180), pitch(-60, 60);
    Camera view = cameras.front();
    for (int trial = 0; trial < 40; ++trial) {
        view.C = Vec3d(offset(rng), offset(rng), offset(rng));
        view.R_wc = worldFromCameraFromMpeg({yaw(rng), pitch(rng), yaw(rng) / 6});
        const double radius = 0.05 + 0.1 * (trial % 5);
        const std::vector<int> kept = camerasWithinWindow(viewCone(view), cameras, radius);
        const std::vector<int> tile =
            camerasWithinWindow(pixelRegionCone(view, 32, 64, 48, 80), cameras, radius);
        for (int y = 0; y < view.height; y += 5) {
            for (int x = 0; x < view.width; x += 5) {
                const Vec3d d = view.rayDirection({x + 0.5, y + 0.5});
                const bool in_tile = x >= 32 && x < 48 && y >= 64 && y < 80;
                for (int c = 0; c < int(cameras.size()); ++c) {
                    const DiskWindow window{Falloff::Linear, radius};
                    if (!(window.weight(view.C, d, cameras[c].C, cameras[c].axis()) > 0)) continue;
                    EXPECT_NE(std::find(kept.begin(), kept.end(), c), kept.end()) << trial;
                    if (in_tile) {
                        EXPECT_NE(std::find(tile.begin(), tile.end(), c), tile.end()) << trial;
                    }
                }
            }
        }
    }
}

// The dev rig's worked example: from the rig centre the worst direction needs R ≈ 0.153 m.
TEST(AutoRadius, CoverageNeedFromTheClassroomRigCentre) {
    ODIBR_REQUIRE_SHARED(dir, "classroom_ico42_256");
    const CameraList rig = readCameraList(dir / "cameras.json");
    std::vector<Camera> inputs;
    for (const auto& e : rig.cameras) inputs.push_back(e.camera);
    std::vector<Camera> views;
    for (const YawPitchRoll a :
         {YawPitchRoll{0, 0, 0}, {90, 0, 0}, {180, 0, 0}, {-90, 0, 0}, {0, 90, 0}, {0, -90, 0}}) {
        Camera v = inputs.front();
        v.C = Vec3d::Zero();
        v.R_wc = worldFromCameraFromMpeg(a);
        views.push_back(v);
    }
    const RadiusChoice choice = chooseAutoRadius(inputs, views, Falloff::Gaussian, 96);
    EXPECT_NEAR(choice.spacing, 0.2186, 5e-4);
    EXPECT_NEAR(choice.needed, 0.153, 0.004);
    EXPECT_EQ(choice.unseen_rays, 0u);
    EXPECT_GE(choice.radius, choice.needed);
}

}  // namespace
}  // namespace odibr
