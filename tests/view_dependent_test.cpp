// View-dependent surfaces: the analysis finds a mirror and the depth of its reflection, the two
// layers render the reflection with its parallax, and a scene without such surfaces renders
// exactly as before.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "hard_case_support.h"
#include "odibr/error.h"
#include "odibr/image_io.h"
#include "odibr/metrics.h"
#include "odibr/render.h"
#include "odibr/view_dependent.h"

namespace odibr {
namespace {

using namespace test;
namespace fs = std::filesystem;

// A 1.2 × 1.0 m mirror 1.5 m ahead of the front rig, facing it, in a 10 cm textured frame; a
// textured wall 4 m ahead around it and one 2.5 m behind the rig, which the mirror shows.
SynthScene framedMirror() {
    SynthScene scene;
    const auto add = [&](const char* name, Shape shape, Texture texture, double mirror = 0) {
        scene.objects.push_back({name, std::move(shape), {std::move(texture), mirror}});
    };
    add("mirror", Quad{{1.5, 0.6, -0.5}, {0, -1.2, 0}, {0, 0, 1.0}}, Texture{}, 0.9);
    add("frame", Quad{{1.502, 0.7, -0.6}, {0, -1.4, 0}, {0, 0, 1.2}},
        noiseTexture({0.55, 0.35, 0.2}, {0.9, 0.75, 0.5}, 0.05));
    add("far wall", Quad{{4, 4, -3}, {0, -8, 0}, {0, 0, 6}},
        noiseTexture({0.1, 0.35, 0.15}, {0.95, 0.95, 0.75}, 0.3));
    add("back wall", Quad{{-2.5, 4, -3}, {0, -8, 0}, {0, 0, 6}},
        noiseTexture({0.95, 0.85, 0.6}, {0.1, 0.15, 0.45}, 0.3));
    return scene;
}

struct MirrorRig {
    SynthScene scene = framedMirror();
    std::vector<Camera> rig = frontRig(cameraSettings(128, 96, 70), 0.15);
    LightField lf = synthLightField(scene, rig);
};

const MirrorRig& mirrorRig() {
    static const MirrorRig rig;
    return rig;
}

// The mask eroded by r pixels: the pixels whose whole (2r + 1)² neighbourhood lies in it.
std::vector<bool> interiorOf(const Image& mask, int r) {
    std::vector<bool> out(mask.pixelCount(), false);
    for (int y = r; y < mask.height - r; ++y) {
        for (int x = r; x < mask.width - r; ++x) {
            bool inside = true;
            for (int v = -r; v <= r && inside; ++v)
                for (int u = -r; u <= r && inside; ++u) inside = mask.at(x + u, y + v) > 0.5f;
            out[std::size_t(y) * mask.width + x] = inside;
        }
    }
    return out;
}

TEST(ViewDependent, FindsTheMirrorAndTheDepthOfItsReflection) {
    const MirrorRig& m = mirrorRig();
    const int centre = 4;
    const std::vector<ParallaxLayer> layers = analyzeViews(m.lf, {centre});
    ASSERT_FALSE(layers[centre].empty());
    const ParallaxLayer& layer = layers[centre];
    Image virtual_depth, mirror;
    renderMirrorTruth(m.scene, m.rig[centre], virtual_depth, mirror);

    const std::vector<bool> interior = interiorOf(mirror, 3);
    std::size_t interior_count = 0, interior_flagged = 0, interior_good = 0, off_mirror_flags = 0;
    for (std::size_t p = 0; p < mirror.pixelCount(); ++p) {
        const bool flagged = layer.flag.pixels[p] > 0;
        if (flagged && !(mirror.pixels[p] > 0.5f)) ++off_mirror_flags;
        if (!interior[p]) continue;
        ++interior_count;
        const float truth = virtual_depth.pixels[p];
        interior_flagged += flagged;
        if (flagged && std::abs(layer.depth.pixels[p] - truth) <= 0.03f * truth) ++interior_good;
    }
    ASSERT_GT(interior_count, 1000u);
    EXPECT_GE(double(interior_good), 0.9 * double(interior_count))
        << interior_good << " of " << interior_count << " interior mirror pixels ("
        << interior_flagged << " flagged)";
    EXPECT_EQ(off_mirror_flags, 0u) << "flagged pixels off the mirror (frame or walls)";
}

TEST(ViewDependent, TwoLayersRenderTheReflectionWithItsParallaxAndKeepTheDepth) {
    const MirrorRig& m = mirrorRig();
    const auto lf = std::make_shared<const LightField>(m.lf);
    // Between cameras, where each input's copy of the reflection lands elsewhere when it is
    // reprojected at the mirror's depth.
    Camera view = m.rig[4];
    view.name = "between";
    view.C += Vec3d(0, 0.07, -0.06);
    Image truth_colour, truth_depth, virtual_depth, mirror;
    renderView(m.scene, view, 3, truth_colour, truth_depth);
    renderMirrorTruth(m.scene, view, virtual_depth, mirror);
    std::vector<std::uint8_t> off_mirror(mirror.pixelCount());
    for (std::size_t p = 0; p < mirror.pixelCount(); ++p)
        off_mirror[p] = !(mirror.pixels[p] > 0.5f);
    const Image truth = srgbEncoded(truth_colour);

    for (const char* method : {"ray", "warp"}) {
        SCOPED_TRACE(method);
        RenderOptions options;
        options.method = methodFromName(method).value();
        options.view_dependent = ViewDependent::Off;
        const Film off = makeRenderer(lf, options, {view})->render(view);
        options.view_dependent = ViewDependent::On;
        options.cache_layers = false;
        const std::vector<ParallaxLayer> layers = parallaxLayersFor(*lf, options);
        const Film on = makeRenderer(lf, options, {view}, layers)->render(view);

        const double before = psnr8(srgbEncoded(off.rgb), truth, off_mirror);
        const double after = psnr8(srgbEncoded(on.rgb), truth, off_mirror);
        EXPECT_GT(after, before + 4.0) << "mirror psnr " << before << " -> " << after;
        // Depth, weight and holes are the geometric layer's alone.
        EXPECT_EQ(on.depth.pixels, off.depth.pixels);
        EXPECT_EQ(on.holes, off.holes);
    }
}

TEST(ViewDependent, ALambertianSceneRendersExactlyAsWithoutTheLayer) {
    const PanelRig rig;
    const auto lf = std::make_shared<const LightField>(rig.lf);
    const Camera view = rig.atCentreInput();
    RenderOptions options;
    options.cache_layers = false;
    ViewDependentReport report;
    const std::vector<ParallaxLayer> layers = parallaxLayersFor(*lf, options, &report);
    EXPECT_EQ(report.screened.size(), lf->views.size());
    for (double share : report.flagged) EXPECT_EQ(share, 0.0);
    const Film automatic = makeRenderer(lf, options, {view}, layers)->render(view);
    options.view_dependent = ViewDependent::Off;
    const Film off = makeRenderer(lf, options, {view})->render(view);
    EXPECT_EQ(automatic.rgb.pixels, off.rgb.pixels);
    EXPECT_EQ(automatic.depth.pixels, off.depth.pixels);
    EXPECT_TRUE(automatic.flag.empty());
}

TEST(ViewDependent, AnalysisFilesRoundTripAndRefuseAMismatch) {
    const MirrorRig& m = mirrorRig();
    const std::vector<ParallaxLayer> layers = analyzeViews(m.lf, {4});
    const fs::path dir = fs::path(testing::TempDir()) / "odibr_vd_layers";
    fs::remove_all(dir);
    writeParallaxLayers(dir, m.lf, layers);
    EXPECT_TRUE(fs::exists(dir / "v004_vd_overview.png"));
    const std::vector<ParallaxLayer> back = readParallaxLayers(dir, m.lf);
    ASSERT_EQ(back.size(), layers.size());
    EXPECT_EQ(back[4].flag.pixels, layers[4].flag.pixels);
    EXPECT_EQ(back[4].depth.pixels, layers[4].depth.pixels);
    EXPECT_TRUE(back[0].empty());

    // A light field with a camera the analysis never saw.
    LightField other = m.lf;
    other.views[0].entry.camera.name = "stranger";
    try {
        (void)readParallaxLayers(dir, other);
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_EQ(e.value(), "stranger");
        EXPECT_NE(e.file().find("layers.json"), std::string::npos);
    }
    // A flag of the wrong size.
    LightField smaller = m.lf;
    smaller.views[4].entry.camera.width = 64;
    try {
        (void)readParallaxLayers(dir, smaller);
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_NE(e.file().find("v004_vd_flag.png"), std::string::npos);
        EXPECT_EQ(e.value(), "128x96");
    }
}

TEST(ViewDependent, TheSharedClassroomHasNothingToFlag) {
    ODIBR_REQUIRE_SHARED(dir, "classroom_ico42_256");
    const LightField lf = loadLightField(dir);
    RenderOptions options;
    options.cache_layers = false;
    ViewDependentReport report;
    (void)parallaxLayersFor(lf, options, &report);
    ASSERT_EQ(report.flagged.size(), lf.views.size());
    for (std::size_t i = 0; i < lf.views.size(); ++i) {
        EXPECT_LT(report.flagged[i], 0.01) << lf.views[i].camera().name;
    }
}

}  // namespace
}  // namespace odibr
