// The ray renderer's fast path (the strongest cameras traced, the others' hits gathered from
// their depth maps) against its exact path (every active camera traced): equal where no
// occlusion edge is, close where one is, and actually taken.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "hard_case_support.h"
#include "odibr/blend.h"
#include "odibr/metrics.h"
#include "odibr/render.h"
#include "odibr/rig.h"
#include "odibr/synth.h"

namespace odibr {
namespace {

using namespace test;

struct Rendered {
    Film film;
    RenderStats stats;
};

Rendered renderWith(const LightField& lf, const Camera& view, bool exact) {
    RenderOptions options;
    options.blend = blendFor(lf, {view});
    options.exact = exact;
    const auto renderer = makeRenderer(std::make_shared<const LightField>(lf), options, {view});
    Film film = renderer->render(view);
    return {std::move(film), renderer->stats()};
}

// A noise-textured room around an icosphere rig, seen from a view between its cameras: creases
// where the walls meet but no surface in front of another.
SynthScene roomScene() {
    SynthScene scene;
    Texture noise{Texture::Pattern::Noise, Vec3d(0.9, 0.7, 0.2), Vec3d(0.1, 0.3, 0.6), 0.4};
    noise.octaves = 3;
    scene.objects.push_back({"room", Box{Vec3d(-3, -2, -4), Vec3d(4, 2.5, 3)}, {noise, 0}});
    return scene;
}

CameraSettings smallCameras() {
    CameraSettings settings;
    settings.width = settings.height = 64;
    settings.fov_deg = 100;
    return settings;
}

double maxColourDifference(const Film& a, const Film& b) {
    double worst = 0;
    for (std::size_t i = 0; i < a.rgb.pixels.size(); ++i) {
        worst = std::max(worst, double(std::abs(a.rgb.pixels[i] - b.rgb.pixels[i])));
    }
    return worst;
}

double maxRelativeDepthDifference(const Film& a, const Film& b) {
    double worst = 0;
    for (std::size_t p = 0; p < a.holes.size(); ++p) {
        if (a.holes[p] || b.holes[p]) continue;
        worst = std::max(
            worst, double(std::abs(a.depth.pixels[p] - b.depth.pixels[p]) / b.depth.pixels[p]));
    }
    return worst;
}

TEST(GatheredHits, EqualTheExactTracesWithoutOcclusionEdges) {
    const SynthScene scene = roomScene();
    const LightField lf =
        synthLightField(scene, makeRig(parseRigSpec("icosphere:1:0.3"), smallCameras()), 2);
    const Camera view = makeCamera(smallCameras(), "view", Vec3d(0.07, -0.05, 0.04),
                                   worldFromCameraFromMpeg({25, 10, 0}));
    const Rendered fast = renderWith(lf, view, false), exact = renderWith(lf, view, true);

    // The fast path was taken: most active cameras gathered, fewer queries than cameras.
    EXPECT_EQ(exact.stats.bvh_queries, exact.stats.camera_rays);
    EXPECT_EQ(exact.stats.gathered, 0u);
    EXPECT_GT(fast.stats.gathered, fast.stats.camera_rays / 2);
    EXPECT_LT(fast.stats.bvh_queries, fast.stats.camera_rays / 2);
    EXPECT_EQ(fast.stats.gathered + fast.stats.bvh_queries, fast.stats.camera_rays);

    EXPECT_EQ(fast.film.holes, exact.film.holes);
    // A gathered hit is the disc a trace meets first. Where coplanar discs of one camera tie
    // along the ray, the trace and the gather may each take another of them: the same point, but
    // another disc's radius in the detail weight; and on the view's border rows a disc met at its
    // rim by one may be missed by the other. Measured: 222 of 4096 pixels differ by more than
    // 1e-5, at most by 0.0027 (0.7 of an 8-bit step); depth by at most 9.5e-5, on border pixels. (Taking each pixel's own disc instead costs up to 0.2 dB on the classroom.)
    std::size_t differing = 0;
    for (std::size_t p = 0; p < fast.film.holes.size(); ++p) {
        for (int k = 0; k < 3; ++k) {
            if (std::abs(fast.film.rgb.pixels[3 * p + k] - exact.film.rgb.pixels[3 * p + k]) >
                1e-5f) {
                ++differing;
                break;
            }
        }
    }
    EXPECT_LE(differing, fast.film.holes.size() / 10);
    EXPECT_LE(maxColourDifference(fast.film, exact.film), 1.0 / 255);
    EXPECT_LE(maxRelativeDepthDifference(fast.film, exact.film), 1e-3);
}

TEST(GatheredHits, StayCloseToTheExactTracesAcrossOcclusionEdges) {
    SynthScene scene = roomScene();
    Texture red{Texture::Pattern::Constant, Vec3d(0.9, 0.1, 0.1), Vec3d(0.9, 0.1, 0.1), 1};
    Texture stripes{Texture::Pattern::Stripes, Vec3d(0.9, 0.9, 0.9), Vec3d(0.1, 0.1, 0.1), 0.1,
                    Vec3d::UnitY()};
    scene.objects.push_back({"ball", Sphere{Vec3d(1.2, 0.2, 0.3), 0.3}, {red, 0}});
    scene.objects.push_back({"post", Cylinder{Vec3d(1.6, -0.5, -2), 0.05, 4}, {stripes, 0}});
    const LightField lf =
        synthLightField(scene, makeRig(parseRigSpec("icosphere:1:0.3"), smallCameras()), 2);
    const Camera view = makeCamera(smallCameras(), "view", Vec3d(0.07, -0.05, 0.04),
                                   worldFromCameraFromMpeg({25, 10, 0}));
    const Rendered fast = renderWith(lf, view, false), exact = renderWith(lf, view, true);
    EXPECT_GT(fast.stats.gathered, fast.stats.camera_rays / 3);

    std::size_t fast_holes = 0, exact_holes = 0, holes_differ = 0;
    for (std::size_t p = 0; p < fast.film.holes.size(); ++p) {
        fast_holes += fast.film.holes[p];
        exact_holes += exact.film.holes[p];
        holes_differ += fast.film.holes[p] != exact.film.holes[p];
    }
    EXPECT_LE(fast_holes, exact_holes);
    EXPECT_EQ(holes_differ, 0u);
    // Beside a silhouette a camera may see a surface in front of the point the traced cameras
    // found, which its depth map there cannot show.
    std::size_t edge_pixels = 0;
    for (int y = 0; y < view.height; ++y) {
        for (int x = 0; x < view.width; ++x) {
            edge_pixels += touchesDepthEdge(exact.film.depth, x, y, kSameSurfaceThreshold);
        }
    }
    EXPECT_GT(edge_pixels, 100u);  // the ball and the post are in view
    // Measured 77.0 dB.
    EXPECT_GE(psnr8(fast.film.rgb, exact.film.rgb, exact.film.holes), 60.0);
}

}  // namespace
}  // namespace odibr
