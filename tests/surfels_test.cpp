// Surfels (ray/surfels): one disc per valid depth pixel, its normal, the radius that covers the
// pixel's footprint without cracks and never bridges a depth edge, the per-pixel edge and
// smooth-block flags, the radius cap at grazing angles, and the planarity rule that keeps a
// grazing plane one surface.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "hard_case_support.h"
#include "odibr/depth_codec.h"
#include "odibr/lightfield.h"
#include "ray/surfels.h"

namespace odibr {
namespace {

using namespace test;

// Where the four corner rays of pixel (x, y) meet a plane through p (camera frame): the
// farthest corner from p, +inf when a ray misses the plane.
double footprintCircumradius(const Camera& cam, int x, int y, const Vec3d& p, const Vec3d& normal) {
    double radius = 0;
    for (const Vec2d& corner :
         {Vec2d(x, y), Vec2d(x + 1, y), Vec2d(x, y + 1), Vec2d(x + 1, y + 1)}) {
        const Vec3d ray = cam.directionCamera(corner);
        const double denom = ray.dot(normal);
        const double s = p.dot(normal) / denom;
        if (!(std::abs(denom) > 1e-12) || !(s > 0)) return std::numeric_limits<double>::infinity();
        radius = std::max(radius, (ray * s - p).norm());
    }
    return radius;
}

// A view whose planar depth is given per pixel (surfels need no colour).
View viewWithDepth(int width, int height, const std::function<float(int x, int y)>& depth,
                   const Vec3d& centre = Vec3d::Zero(), const YawPitchRoll& angles = {},
                   double fov_deg = 70) {
    View v;
    v.entry.camera = perspectiveView(cameraSettings(width, height, fov_deg), centre, angles);
    v.color = Image(width, height, 3, 0.5f);
    v.depth = Image(width, height, 1);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) v.depth.at(x, y) = depth(x, y);
    }
    return v;
}

// The camera-frame point a surfel stands for: its centre, back in the camera's frame.
Vec3d cameraPoint(const View& v, const SurfelSet& s, std::size_t i) {
    return v.camera().toCamera(s.centre(i).cast<double>() + s.origin);
}

// Slots follow the scanline order of the valid pixels; each centre is its pixel centre
// unprojected (within float rounding of the offset from `origin`).
TEST(Surfels, OneSurfelPerValidPixel) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const View v = viewWithDepth(16, 12,
                                 [&](int x, int y) {
                                     if ((x + 3 * y) % 7 == 0) return 0.0f;
                                     if (x == 5 && y == 4) return nan;
                                     return 1.5f + 0.01f * float(x) + 0.02f * float(y);
                                 },
                                 {1000, -20, 3}, {20, -5, 3});
    const Vec3d origin(1000.1, -20.2, 3.3);
    const SurfelSet s = buildSurfels(v, origin);
    std::vector<std::uint32_t> valid;
    for (std::uint32_t p = 0; p < 16 * 12; ++p) {
        if (isValidDepth(v.depth.pixels[p])) valid.push_back(p);
    }
    ASSERT_EQ(valid.size(), 16u * 12 - 28 - 1);
    ASSERT_EQ(s.size(), valid.size());
    EXPECT_EQ(s.origin, origin);
    EXPECT_EQ(s.pixel_flags.size(), 16u * 12);
    for (std::size_t i = 0; i < s.size(); ++i) {
        ASSERT_EQ(s.pixel(i), valid[i]) << i;
        const int x = int(valid[i] % 16), y = int(valid[i] / 16);
        const Vec3d expected = v.camera().unprojectCamera({x + 0.5, y + 0.5}, v.depth.at(x, y));
        EXPECT_LE((cameraPoint(v, s, i) - expected).norm(), 1e-6) << x << "," << y;
        EXPECT_GT(s.radius(i), 0.0f);
        EXPECT_NEAR(s.normal(i).norm(), 1.0f, 1e-6f);
    }
}

// A tilted plane: every normal is the plane's (within float rounding), and every disc's radius
// is the circumradius of its pixel's footprint on the plane (and its rounding margin), so that
// the discs of neighbouring pixels cover the plane without cracks and reach no farther.
TEST(Surfels, PlaneNormalsExactAndRadiiCoverThePixelFootprint) {
    // The plane n·p = d in the camera frame, met at 24° incidence on the axis and up to 45° in
    // the corners; neighbouring depths differ by less than the 5 % edge threshold.
    const Vec3d n = Vec3d(0.4, -0.2, -1).normalized();
    const double d = -2.0;
    View v = viewWithDepth(48, 36, [](int, int) { return 1.0f; }, {0.2, 0.1, -0.3}, {-15, 10, 30});
    for (int y = 0; y < 36; ++y) {
        for (int x = 0; x < 48; ++x) {
            const Vec3d ray = v.camera().unprojectCamera({x + 0.5, y + 0.5}, 1.0);
            v.depth.at(x, y) = float(d / n.dot(ray));
        }
    }
    const SurfelSet s = buildSurfels(v, v.camera().C);
    ASSERT_EQ(s.size(), 48u * 36);
    const Vec3d n_world = v.camera().R_wc * n;
    double worst_normal = 0, worst_radius = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const int x = int(s.pixel(i) % 48), y = int(s.pixel(i) / 48);
        worst_normal = std::max(worst_normal, (s.normal(i).cast<double>() - n_world).norm());
        const Vec3d p = cameraPoint(v, s, i);
        const double footprint = footprintCircumradius(v.camera(), x, y, p, n);
        const double cover =
            footprint + discCoverMargin(footprint, (s.centre(i).cast<double>()).norm());
        worst_radius = std::max(worst_radius, std::abs(s.radius(i) / cover - 1));
        EXPECT_EQ(s.pixel_flags[s.pixel(i)] & kEdgePixel, 0) << x << "," << y;
    }
    // Measured: 3.5e-6 and 3.1e-6 (float depth and centres); discs facing the camera would miss
    // the footprint by up to 43 %.
    EXPECT_LE(worst_normal, 1e-5);
    EXPECT_LE(worst_radius, 1e-5);
}

// A step: the left 8 columns at 1 m, the right 8 at 1.5 m, fronto-parallel. Both sides keep
// discs facing the camera, and the flags mark exactly the two columns beside the step (edge
// pixels) and the 4 × 4 blocks that do not touch them (smooth blocks).
TEST(Surfels, DepthStepFlagsEdgePixelsAndSmoothBlocks) {
    const View v = viewWithDepth(16, 12, [](int x, int) { return x < 8 ? 1.0f : 1.5f; });
    const SurfelSet s = buildSurfels(v, Vec3d::Zero());
    ASSERT_EQ(s.size(), 16u * 12);
    for (std::size_t i = 0; i < s.size(); ++i) {
        const Vec3d normal = v.camera().R_wc.transpose() * s.normal(i).cast<double>();
        EXPECT_LE((normal - Vec3d(0, 0, -1)).norm(), 1e-6) << "surfel " << i;
    }
    for (int y = 0; y < 12; ++y) {
        for (int x = 0; x < 16; ++x) {
            const std::uint8_t flags = s.pixel_flags[std::size_t(y) * 16 + x];
            const bool edge = x == 7 || x == 8;
            // The block from (x − 1, y − 1) to (x + 2, y + 2) inside the image, clear of both.
            const bool smooth =
                x >= 1 && y >= 1 && x <= 16 - 3 && y <= 12 - 3 && (x + 2 <= 6 || x - 1 >= 9);
            EXPECT_EQ(bool(flags & kEdgePixel), edge) << x << "," << y;
            EXPECT_EQ(bool(flags & kSmoothBlock), smooth) << x << "," << y;
        }
    }
}

// The top half a plane turned 62° about the image's vertical axis (neighbouring depths within
// 3.2 %, so one surface whose footprints are 2–4.5 pixels long and one pixel high), the bottom
// half a wall 5 m away. A circumscribing disc would reach the rays of the wall's pixels below
// it; no disc of the near surface covers any of them, so the gap between the two stays a hole.
TEST(Surfels, DepthEdgesAreNeverBridged) {
    const int w = 64, h = 48;
    const double tilt = radians(62);
    const Vec3d n(std::sin(tilt), 0, -std::cos(tilt));  // through (0, 0, 1), facing the camera
    View v = viewWithDepth(
        w, h, [](int, int) { return 5.0f; }, Vec3d::Zero(), {}, 30);
    const Camera& cam = v.camera();
    for (int y = 0; y < h / 2; ++y) {
        for (int x = 0; x < w; ++x) {
            const Vec3d ray = cam.unprojectCamera({x + 0.5, y + 0.5}, 1.0);
            v.depth.at(x, y) = float(n.z() / n.dot(ray));
        }
    }
    const SurfelSet s = buildSurfels(v, Vec3d::Zero());
    ASSERT_EQ(s.size(), std::size_t(w) * h);
    std::size_t near_beside_step = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const int x = int(s.pixel(i) % w), y = int(s.pixel(i) / w);
        if (y >= h / 2) continue;
        const Vec3d centre = cameraPoint(v, s, i);
        const Vec3d normal = cam.R_wc.transpose() * s.normal(i).cast<double>();
        ASSERT_LE((normal - n).norm(), 1e-5) << x << "," << y;
        for (int fy = h / 2; fy < h; ++fy) {
            for (int fx = std::max(0, x - 8); fx < std::min(w, x + 9); ++fx) {
                // Where the wall pixel's centre ray meets the near disc's plane.
                const Vec3d ray = cam.directionCamera({fx + 0.5, fy + 0.5});
                const Vec3d hit = ray * (centre.dot(n) / ray.dot(n));
                EXPECT_GT((hit - centre).norm(), double(s.radius(i)))
                    << "the disc of " << x << "," << y << " covers " << fx << "," << fy;
            }
        }
        near_beside_step += y == h / 2 - 1;
    }
    EXPECT_EQ(near_beside_step, std::size_t(w));
}

// A missing pixel is an edge for its 8 neighbours, and no smooth block contains it.
TEST(Surfels, MissingDepthFlagsItsNeighbours) {
    const View v =
        viewWithDepth(16, 12, [](int x, int y) { return x == 6 && y == 5 ? 0.0f : 2.0f; });
    const SurfelSet s = buildSurfels(v, Vec3d::Zero());
    ASSERT_EQ(s.size(), 16u * 12 - 1);
    for (int y = 0; y < 12; ++y) {
        for (int x = 0; x < 16; ++x) {
            const std::uint8_t flags = s.pixel_flags[std::size_t(y) * 16 + x];
            const bool beside = std::abs(x - 6) <= 1 && std::abs(y - 5) <= 1 && !(x == 6 && y == 5);
            const bool block_clear = x + 2 < 5 || x - 1 > 7 || y + 2 < 4 || y - 1 > 6;
            EXPECT_EQ(bool(flags & kEdgePixel), beside) << x << "," << y;
            EXPECT_EQ(bool(flags & kSmoothBlock),
                      x >= 1 && y >= 1 && x <= 13 && y <= 9 && block_clear)
                << x << "," << y;
        }
    }
}

// A floor seen from 0.3 m above, out to the horizon: the farther rows meet it at up to ≈ 89.9°.
SynthScene grazingFloor(double wall_distance) {
    SynthScene scene;
    const Texture floor = noiseTexture({0.7, 0.6, 0.4}, {0.2, 0.3, 0.5}, 0.2);
    scene.objects.push_back(
        {"floor", Quad{{0, 300, -0.3}, {wall_distance, 0, 0}, {0, -600, 0}}, {floor, 0}});
    if (wall_distance < 300) {
        const Texture wall = noiseTexture({0.3, 0.6, 0.7}, {0.8, 0.8, 0.7}, 0.3);
        scene.objects.push_back(
            {"wall", Quad{{wall_distance, 300, -0.3}, {0, -600, 0}, {0, 0, 20}}, {wall, 0}});
    }
    return scene;
}

// No surfel's radius exceeds max_stretch × its camera-facing footprint (with the discs'
// margin, within float rounding: 1e-5 relative) unless the floor's footprint is larger: pixels
// whose inverse depth is collinear with their neighbours' along both axes lie on a proven plane and
// cover their whole footprint, however grazing; beside the horizon (no depth above) the cap still
// binds.
TEST(HardCases, GrazingSurfelsExceedTheRadiusCapOnlyOnAProvenPlane) {
    const SynthScene scene = grazingFloor(300);
    const Camera cam = perspectiveView(cameraSettings(48, 48), Vec3d::Zero(), {0, 0, 0});
    const LightField lf = synthLightField(scene, {cam}, 1);
    const SurfelSettings settings;
    const SurfelSet surfels = buildSurfels(lf.views[0], Vec3d::Zero(), settings);
    ASSERT_GT(surfels.size(), 48u * 20);
    const Vec3d floor_normal = cam.R_wc.transpose() * Vec3d::UnitZ();
    std::size_t beyond_cap = 0, uncapped = 0;
    for (std::size_t i = 0; i < surfels.size(); ++i) {
        // A surfel's centre is its pixel's centre unprojected.
        const Vec3d world = surfels.centre(i).cast<double>() + surfels.origin;
        const auto projected = cam.project(world);
        ASSERT_TRUE(projected.has_value());
        const int x = int(projected->pixel.x()), y = int(projected->pixel.y());
        const Vec3d p = cam.toCamera(world);
        const double facing = footprintCircumradius(cam, x, y, p, -p.normalized());
        const double cap = settings.max_stretch * facing;
        const double footprint = footprintCircumradius(cam, x, y, p, floor_normal);
        const double radius = surfels.radius(i);
        ASSERT_TRUE(std::isfinite(radius) && radius > 0) << x << "," << y;
        const double bound = std::max(cap, footprint);
        EXPECT_LE(radius, (bound + discCoverMargin(bound, world.norm())) * (1 + 1e-5))
            << x << "," << y;
        if (footprint > 1.01 * cap) {
            ++beyond_cap;
            uncapped += radius >= footprint * (1 - 1e-4);
        }
    }
    EXPECT_GT(uncapped, 48u) << "rows of the plane cover their footprints beyond the cap";
    EXPECT_LT(uncapped, beyond_cap) << "the cap binds on the row beside the horizon";
}

// Rendering the grazing floor: no disc stands in front of the true surface by more than the
// depth step to a neighbouring pixel (or 5 %, where that is smaller) on more than 0.5 % of the
// covered pixels: the floor's discs lie in its plane, also where rows differ by more than the
// 5 % edge threshold.
TEST_P(BothRenderers, GrazingFloorGrowsNoDiscs) {
    const std::string method = GetParam();
    const SynthScene scene = grazingFloor(6);
    const LightField lf = synthLightField(scene, frontRig(cameraSettings(48, 48), 0.05));
    const Camera view = perspectiveView(cameraSettings(48, 48), {0.01, 0.015, -0.01}, {0, 0, 0});
    const Film film = renderAuto(method, lf, view);
    ASSERT_TRUE(filmIsSane(film, rayWeightBound(method, lf)));
    const Truth truth = truthOf(scene, view);
    std::size_t covered = 0, in_front = 0;
    for (std::size_t p = 0; p < film.holes.size(); ++p) {
        if (film.holes[p] || truth.depth.pixels[p] == 0) continue;
        ++covered;
        const double reach = std::max(0.05, neighbourChange(truth.depth, p));
        in_front += film.depth.pixels[p] < (1 - reach) * truth.depth.pixels[p];
    }
    EXPECT_LE(double(in_front), 0.005 * double(covered)) << method;
    const Tolerance tol{method == "ray" ? 1e-3 : 1e-2, 0.97, 0.05, 30};
    expectMatchesTruth(method, film, truth, "grazing floor", tol);
}

// One camera facing a flat wall and views at its own pose whose pixel centres fall exactly on
// its pixel corners (half, a quarter, 2 × 2 and 1 × 1 of its resolution), beside them (31², 33²)
// and on its pixel centres: every ray meets a disc, traced or gathered. A corner lies exactly
// as far from the four discs around it as their radius.
TEST(Surfels, RaysThroughExactPixelCornersMeetADisc) {
    LightField lf;
    lf.views.push_back(viewWithDepth(
        64, 64, [](int, int) { return 2.0f; }, Vec3d::Zero(), {}, 90));
    const auto shared = std::make_shared<const LightField>(lf);
    for (const bool exact : {false, true}) {
        RenderOptions options;
        options.blend.window.radius = 0.1;
        options.exact = exact;
        const auto renderer = makeRenderer(shared, options, {});
        for (const int n : {64, 32, 16, 2, 1, 31, 33}) {
            const Film film =
                renderer->render(perspectiveView(cameraSettings(n, n, 90), Vec3d::Zero(), {}));
            EXPECT_EQ(film.holeFraction(), 0.0) << n << "² view" << (exact ? ", exact" : "");
        }
    }
}

// A floor out to the horizon, seen level, rolled 30°, and through a 0.1° field of view with the
// horizon on the diagonal: no disc grows beyond kMaxPlaneStretch camera-facing footprints (the
// building cost stays in proportion to the pixels), and each records a reach of at least its
// radius in pixel pitches, up to the largest the flags hold.
TEST(Surfels, DiscsBesideAHorizonStayBounded) {
    const SynthScene scene = grazingFloor(300);
    struct Case {
        double roll_deg, fov_deg;
    };
    // The 0.1° view looks down at the floor's far edge, 300 m out.
    for (const Case c : {Case{0, 90}, Case{30, 90}, Case{45, 0.1}}) {
        const double pitch = c.fov_deg < 1 ? degrees(std::atan(0.3 / 300)) : 0.0;
        const Camera cam = perspectiveView(cameraSettings(64, 64, c.fov_deg), Vec3d::Zero(),
                                           {0, pitch, c.roll_deg});
        const LightField lf = synthLightField(scene, {cam}, 1);
        const SurfelSet surfels = buildSurfels(lf.views[0], Vec3d::Zero());
        ASSERT_GT(surfels.size(), 64u * 16) << c.roll_deg << "° roll, " << c.fov_deg << "° fov";
        std::size_t beyond_four = 0;
        for (std::size_t i = 0; i < surfels.size(); ++i) {
            const std::uint32_t pixel = surfels.pixel(i);
            const int x = int(pixel % 64), y = int(pixel / 64);
            const Vec3d p = cam.toCamera(surfels.centre(i).cast<double>() + surfels.origin);
            const double circumradius = footprintCircumradius(cam, x, y, p, -p.normalized());
            const double facing = circumradius + discCoverMargin(circumradius, p.norm());
            const double radius = surfels.radius(i);
            const std::string where = std::to_string(x) + "," + std::to_string(y) + " at " +
                                      std::to_string(c.roll_deg) + "° roll, " +
                                      std::to_string(c.fov_deg) + "° fov";
            ASSERT_TRUE(std::isfinite(radius) && radius > 0) << where;
            ASSERT_LE(radius, kMaxPlaneStretch * facing * (1 + 1e-5)) << where;
            const double pitches = radius / facing * std::sqrt(0.5);
            beyond_four += pitches > 4;
            EXPECT_GE(discReachPixels(surfels.pixel_flags[pixel]),
                      std::min(pitches, 0.5 * kMaxDiscReach) * (1 - 1e-6))
                << where;
        }
        EXPECT_GT(beyond_four, 0u) << "some discs beside the horizon are long";
    }
}

}  // namespace
}  // namespace odibr
