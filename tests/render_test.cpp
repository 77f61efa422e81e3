// Both renderers against exact truth: identities, analytic scenes, the path-traced classroom,
// and the numerical hard cases of the rig itself: the view at or on an input camera, a single
// camera, tiny images, duplicated cameras and a rig 10 km from the world origin.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "hard_case_support.h"
#include "odibr/blend.h"
#include "odibr/camera_convert.h"
#include "odibr/image_io.h"
#include "odibr/lightfield.h"
#include "odibr/metrics.h"
#include "odibr/render.h"
#include "odibr/rig.h"
#include "odibr/synth.h"

namespace odibr {
namespace {

using namespace test;

const std::filesystem::path kSample =
    std::filesystem::path(ODIBR_SOURCE_DIR) / "data" / "classroom_front";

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
    const auto renderer = test::rendererFor(GetParam(), lf, blendFor(lf, {input.camera()}));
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
    const Film film = test::rendererFor("ray", lf, blendFor(lf, {view}))->render(view);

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

// A striped wall with a ball and a thin rod in front of it, seen by a 3 × 3 rig of 128² inputs,
// and a view among them: silhouettes to anti-alias.
struct Silhouettes {
    SynthScene scene;
    CameraSettings settings;
    LightField lf;
    Camera view;
    Image truth_color, truth_depth;

    Silhouettes() {
        Texture stripes{Texture::Pattern::Stripes, Vec3d(0.9, 0.8, 0.3), Vec3d(0.1, 0.2, 0.5), 0.2,
                        Vec3d::UnitY()};
        scene.objects.push_back(
            {"wall", Quad{Vec3d(3, -4, -4), Vec3d(0, 8, 0), Vec3d(0, 0, 8)}, {stripes, 0}});
        Texture red{Texture::Pattern::Constant, Vec3d(0.9, 0.1, 0.1), Vec3d(0.9, 0.1, 0.1), 1};
        scene.objects.push_back({"ball", Sphere{Vec3d(1.2, 0.1, 0.0), 0.25}, {red, 0}});
        scene.objects.push_back({"rod", Cylinder{Vec3d(1.6, -0.35, -2), 0.012, 4}, {red, 0}});
        settings.width = settings.height = 128;
        settings.fov_deg = 70;
        lf = synthLightField(scene, makeRig(parseRigSpec("plane:3:3:0.05"), settings), 4);
        view = makeCamera(settings, "view", Vec3d(0, 0.012, -0.008),
                          worldFromCameraFromMpeg({2, -1, 0}));
        renderView(scene, view, 4, truth_color, truth_depth);
    }

    // The view with n × n rays per edge pixel and the band as s × s sub-pixels.
    [[nodiscard]] Film render(int edge_samples, int subdivision) const {
        RenderOptions options;
        options.blend = blendFor(lf, {view});
        options.edge_samples_per_axis = edge_samples;
        options.edge_subdivision = subdivision;
        return makeRenderer(std::make_shared<const LightField>(lf), options, {view})->render(view);
    }

    // Colour changes only on or beside the render's own depth edges (3 × 3 of an edge pixel);
    // how many pixels changed.
    [[nodiscard]] std::size_t changedOnlyBesideEdges(const Film& before, const Film& after) const {
        EXPECT_EQ(after.depth.pixels, before.depth.pixels);
        EXPECT_EQ(after.holes, before.holes);
        std::size_t changed = 0;
        for (int y = 0; y < view.height; ++y) {
            for (int x = 0; x < view.width; ++x) {
                const std::size_t p = std::size_t(y) * view.width + x;
                if (std::equal(&after.rgb.pixels[3 * p], &after.rgb.pixels[3 * p + 3],
                               &before.rgb.pixels[3 * p]))
                    continue;
                ++changed;
                bool near_edge = false;
                for (int ny = std::max(0, y - 1); ny <= std::min(view.height - 1, y + 1); ++ny) {
                    for (int nx = std::max(0, x - 1); nx <= std::min(view.width - 1, x + 1); ++nx) {
                        near_edge = near_edge ||
                                    touchesDepthEdge(before.depth, nx, ny, kSameSurfaceThreshold);
                    }
                }
                EXPECT_TRUE(near_edge) << x << "," << y;
            }
        }
        return changed;
    }

    // PSNR of a film on the truth's depth-edge band.
    [[nodiscard]] double bandPsnr(const Film& film) const {
        const std::vector<std::uint8_t> band = depthEdgeBand(truth_depth);
        std::vector<std::uint8_t> outside(band.size());
        for (std::size_t p = 0; p < band.size(); ++p) outside[p] = !band[p] || film.holes[p];
        return psnr8(srgbEncoded(film.rgb), srgbEncoded(truth_color), outside);
    }
};

// The depth-edge band at sub-pixel scale changes colour in the band alone (depth and holes stay
// the pixel centre's) and brings the colour of silhouettes closer to the anti-aliased truth.
TEST(RayRenderer, SubpixelEdgeBandChangesOnlyItsColourAndSharpensSilhouettes) {
    const Silhouettes s;
    const Film pixel = s.render(3, 1), sub = s.render(3, 2);
    EXPECT_GT(s.changedOnlyBesideEdges(pixel, sub), 100u);
    // Measured 29.28 dB at pixel scale and 29.55 dB with sub-pixels.
    const double before = s.bandPsnr(pixel), after = s.bandPsnr(sub);
    EXPECT_GT(after, before + 0.15) << before << " -> " << after << " dB";
}

// The band's two settings act on their own: with one ray per edge pixel, sub-pixels of 2 × 2
// and 4 × 4 still anti-alias the band's colour, each differently.
TEST(RayRenderer, EdgeSubdivisionActsWithOneEdgeSample) {
    const Silhouettes s;
    const Film centre = s.render(1, 1), two = s.render(1, 2), four = s.render(1, 4);
    EXPECT_GT(s.changedOnlyBesideEdges(centre, two), 100u);
    EXPECT_GT(s.changedOnlyBesideEdges(centre, four), 100u);
    EXPECT_NE(two.rgb.pixels, four.rgb.pixels);
    EXPECT_GT(s.bandPsnr(two), s.bandPsnr(centre) + 0.15);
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
        const auto renderer = test::rendererFor(method, lf, blendFor(lf, {view}));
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
        BlendSettings blend = blendFor(one, {own});
        // Anti-aliasing would re-filter the input's edges.
        const std::unique_ptr<Renderer> renderer = test::rendererFor(method, one, blend, {}, false);
        const Film identity = renderer->render(own);
        EXPECT_LT(identity.holeFraction(), 1e-3) << method;
        EXPECT_GE(psnrAgainst(identity, one.views.front().color), 45.0) << method;
        // From all inputs, a view beside the first: every direction has a camera.
        const auto all = test::rendererFor(method, lf, blendFor(lf, {beside}));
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
    const BlendSettings blend = blendFor(lf, gt.cameras());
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

// The view at the centre input's exact pose, and at its centre turned away from its axis.
TEST_P(BothRenderers, ViewAtAnInputCentre) {
    const std::string method = GetParam();
    const PanelRig panel;
    const LightField& lf = panel.lf;
    const Camera turned = perspectiveView(cameraSettings(40, 40, 60), panel.rig[4].C, {12, -8, 5});
    for (const Camera& view : {panel.atCentreInput(), turned}) {
        const Film film = renderAuto(method, lf, view);
        ASSERT_TRUE(filmIsSane(film, rayWeightBound(method, lf)));
        expectMatchesTruth(method, film, truthOf(panel.scene, view), method + " at v004",
                           toleranceOf(method));
    }
}

// The view centre exactly on the rig's plane (s = 0 for every camera: each camera's weight is
// the same for all of the view's lines).
TEST_P(BothRenderers, ViewOnTheInputPlane) {
    const std::string method = GetParam();
    const SynthScene scene = planeAndPanel();
    const LightField lf = synthLightField(scene, frontRig(cameraSettings(40, 40)));
    const Camera view = perspectiveView(cameraSettings(40, 40, 80), {0, 0.05, 0.03}, {-6, 4, 0});
    const Film film = renderAuto(method, lf, view);
    ASSERT_TRUE(filmIsSane(film, rayWeightBound(method, lf)));
    expectMatchesTruth(method, film, truthOf(scene, view), "on the plane", toleranceOf(method));
}

// Rebasing on the rig centre keeps the result of the same rig and view at the origin: depth
// within 1e-4 relative, colour within 50 dB PSNR, holes within 0.2 % of the pixels.
TEST_P(BothRenderers, RigTenKilometresOutMatchesRigAtOrigin) {
    const std::string method = GetParam();
    const LightField here = synthLightField(planeAndBall(), frontRig(cameraSettings(40, 40)));
    LightField there = here;
    for (View& v : there.views) v.entry.camera.C += kFarAway;
    const Camera view = perspectiveView(cameraSettings(40, 40, 80), {0.03, -0.02, 0.01}, {7, 4, 2});
    Camera view_there = view;
    view_there.C += kFarAway;
    const Film a = renderAuto(method, here, view), b = renderAuto(method, there, view_there);
    ASSERT_TRUE(filmIsSane(b, rayWeightBound(method, there)));
    std::size_t both = 0, differ = 0;
    double worst = 0;
    std::vector<std::uint8_t> either_hole(a.holes.size());
    for (std::size_t p = 0; p < a.holes.size(); ++p) {
        either_hole[p] = a.holes[p] || b.holes[p];
        differ += a.holes[p] != b.holes[p];
        if (either_hole[p]) continue;
        ++both;
        worst = std::max(
            worst, std::abs(double(b.depth.pixels[p]) - a.depth.pixels[p]) / a.depth.pixels[p]);
    }
    EXPECT_GT(both, a.holes.size() * 9 / 10);
    EXPECT_LE(double(differ), 0.002 * double(a.holes.size())) << method;
    EXPECT_LE(worst, 1e-4) << method;
    EXPECT_GE(psnr8(srgbEncoded(b.rgb), srgbEncoded(a.rgb), either_hole), 50.0) << method;
}

// One input camera: the auto radius is positive and finite, and views at its centre and 4 cm
// away render within the usual tolerances (holes: what the one camera never saw, ≤ 10 %).
TEST_P(BothRenderers, SingleInputCamera) {
    const std::string method = GetParam();
    const SynthScene scene = planeAndPanel();
    const LightField lf = synthLightField(scene, {frontRig(cameraSettings(40, 40))[4]});
    for (const Camera& view :
         {perspectiveView(cameraSettings(40, 40, 80), Vec3d::Zero(), {5, -3, 2}),
          perspectiveView(cameraSettings(40, 40, 80), {0.03, 0.02, -0.01}, {-4, 2, 0})}) {
        const BlendSettings blend = blendFor(lf, {view});
        EXPECT_TRUE(std::isfinite(blend.window.radius) && blend.window.radius > 0);
        const Film film = renderWith(method, lf, view, blend);
        ASSERT_TRUE(filmIsSane(film, rayWeightBound(method, lf)));
        Tolerance tol = toleranceOf(method);
        tol.holes = 0.1;
        expectMatchesTruth(method, film, truthOf(scene, view), "single camera", tol);
    }
}

// Inputs and views of 1×1, 3×2 and 2×3 pixels (and a 16×12 view of tiny inputs): finite films;
// a view at an input's own pose and size has no holes and its depth within the tolerance; the
// others' covered depth within 5 % of the plane's.
TEST_P(BothRenderers, TinyImages) {
    const std::string method = GetParam();
    const SynthScene scene = makeScene("plane");
    for (const Resolution input : {Resolution{1, 1}, {3, 2}, {2, 3}}) {
        const std::vector<Camera> rig = frontRig(cameraSettings(input.width, input.height));
        const LightField lf = synthLightField(scene, rig);
        Camera own = rig[4];
        own.name = "view";
        std::vector<Camera> views{own};
        for (const Resolution size : {Resolution{1, 1}, {3, 2}, {2, 3}, {16, 12}}) {
            views.push_back(perspectiveView(cameraSettings(size.width, size.height, 80),
                                            {0.01, 0.02, -0.01}, {3, -2, 0}));
        }
        for (std::size_t k = 0; k < views.size(); ++k) {
            const std::string label = method + " input " + std::to_string(input.width) + "x" +
                                      std::to_string(input.height) + " view " +
                                      std::to_string(views[k].width) + "x" +
                                      std::to_string(views[k].height);
            const Film film = renderAuto(method, lf, views[k]);
            ASSERT_TRUE(filmIsSane(film, rayWeightBound(method, lf))) << label;
            const Truth truth = truthOf(scene, views[k]);
            const DepthAgreement a =
                depthAgreement(method, film, truth.depth, k == 0 ? toleranceOf(method).depth : 0.1);
            EXPECT_EQ(a.within, a.covered) << label << ": " << a;
            if (k == 0) {
                EXPECT_EQ(a.covered, a.truth_pixels) << label;
            }
        }
    }
}

// Every camera twice (same pose, another name) renders what the rig renders once: the same
// radius, holes and depth within 1e-5 relative, colour within 60 dB; one camera twice keeps
// the usual tolerances.
TEST_P(BothRenderers, DuplicatedCameras) {
    const std::string method = GetParam();
    const SynthScene scene = planeAndPanel();
    const LightField once = synthLightField(scene, frontRig(cameraSettings(40, 40)));
    LightField twice = once, one_twice = once;
    for (const View& v : once.views) {
        twice.views.push_back(v);
        twice.views.back().entry.camera.name += "_again";
    }
    one_twice.views.push_back(once.views[4]);
    one_twice.views.back().entry.camera.name += "_again";
    const Camera view = perspectiveView(cameraSettings(40, 40, 80), {0.03, -0.02, 0.01}, {7, 4, 2});
    const BlendSettings blend = blendFor(once, {view});
    EXPECT_EQ(blendFor(twice, {view}).window.radius, blend.window.radius);
    const Film a = renderWith(method, once, view, blend),
               b = renderWith(method, twice, view, blend);
    ASSERT_TRUE(filmIsSane(b, rayWeightBound(method, twice)));
    EXPECT_EQ(a.holes, b.holes) << method;
    double worst = 0;
    for (std::size_t p = 0; p < a.holes.size(); ++p) {
        if (a.holes[p] || b.holes[p]) continue;
        worst = std::max(
            worst, std::abs(double(b.depth.pixels[p]) - a.depth.pixels[p]) / a.depth.pixels[p]);
    }
    EXPECT_LE(worst, 1e-5) << method;
    EXPECT_GE(psnr8(srgbEncoded(b.rgb), srgbEncoded(a.rgb), a.holes), 60.0) << method;
    const Film c = renderWith(method, one_twice, view, blendFor(one_twice, {view}));
    ASSERT_TRUE(filmIsSane(c, rayWeightBound(method, one_twice)));
    expectMatchesTruth(method, c, truthOf(scene, view), "one camera twice", toleranceOf(method));
}

}  // namespace
}  // namespace odibr
