// The disk window (window/): weights of lines parallel to an input camera's plane and through
// its centre, the cones that cull cameras per view and per tile, the auto radius, and renders
// at the extremes of the radius.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "hard_case_support.h"
#include "odibr/camera_json.h"
#include "odibr/disk_window.h"
#include "odibr/lightfield.h"

namespace odibr {
namespace {

using namespace test;

const std::filesystem::path kSample =
    std::filesystem::path(ODIBR_SOURCE_DIR) / "data" / "classroom_front";

// The window denominator dot(d, a) → 0: the distance is +inf (weight 0) below the relative
// tolerance 1e-7 and finite above it, never NaN, for float and double, for the virtual centre
// off and exactly on the plane, and for degenerate directions.
template <typename Vec>
void expectParallelLinesSafe() {
    using Scalar = typename Vec::Scalar;
    const Vec a = Vec(1, 2, 2).normalized(), C(0.3f, -0.2f, 0.1f);
    const Vec u = a.unitOrthogonal(), v = a.cross(u);
    const Scalar tiny = std::numeric_limits<Scalar>::denorm_min();
    for (const Vec& O : {Vec(-0.5f, 0.4f, -0.3f), Vec(C + Scalar(0.05) * u)}) {  // off, on plane
        for (const double denom : {0.0, double(tiny), -double(tiny), 1e-30, -1e-30, 1e-12, 9e-8,
                                   1.1e-7, 1e-6, 1e-3, -1e-3, 0.5}) {
            for (const Scalar scale : {Scalar(1e-20), Scalar(1), Scalar(1e20)}) {
                const Vec d = scale * (Scalar(denom) * a + u + Scalar(0.3) * v);
                const Scalar rho = windowDistance(O, d, C, a);
                ASSERT_FALSE(std::isnan(rho)) << denom << " " << scale;
                ASSERT_GE(rho, Scalar(0));
                // In float, d·a of the smallest denominators is rounding noise of either sign.
                const bool crosses = d.dot(a) > Scalar(1e-7) * d.norm();
                EXPECT_EQ(std::isinf(rho), !crosses) << denom << " " << scale;
                if (std::abs(denom) <= 1e-12) {
                    EXPECT_TRUE(std::isinf(rho)) << denom << " " << scale;
                }
                for (const Falloff f : {Falloff::Gaussian, Falloff::Linear}) {
                    const Scalar w = DiskWindow{f, 0.2}.weight(O, d, C, a);
                    ASSERT_TRUE(std::isfinite(w) && w >= 0 && w <= 1) << w;
                    if (std::isinf(rho)) {
                        EXPECT_EQ(w, Scalar(0));
                    }
                }
            }
        }
        // A zero direction crosses nothing.
        const DiskWindow window{Falloff::Linear, 0.2};
        EXPECT_EQ(window.weight(O, Vec(Vec::Zero()), C, a), Scalar(0));
    }
}

TEST(HardCases, DiskWindowParallelLinesWeighZeroAndStayFinite) {
    expectParallelLinesSafe<Vec3f>();
    expectParallelLinesSafe<Vec3d>();
}

// A view that looks along the inputs' planes (its middle column is parallel to them, columns to
// one side look away from every input), from behind the rig and from exactly on its plane.
// Nothing non-finite anywhere, lines that no input looks along are holes, and the rest matches
// truth where covered.
TEST_P(BothRenderers, RaysNearlyParallelToInputPlanes) {
    const std::string method = GetParam();
    const SynthScene scene = planeAndPanel();
    const LightField lf = synthLightField(scene, frontRig(cameraSettings(40, 40)));
    for (const Vec3d& centre : {Vec3d(-0.3, 0, 0), Vec3d(0, 0.02, 0.01)}) {
        // Yaw 90: looks along +Y, image right is +X; 33 columns put column 16's centre on the
        // optical axis, parallel to every input plane.
        const Camera view = perspectiveView(cameraSettings(33, 21, 100), centre, {90, 0, 0});
        const Film film = renderAuto(method, lf, view);
        ASSERT_TRUE(filmIsSane(film, rayWeightBound(method, lf))) << centre.transpose();
        std::size_t parallel = 0;
        for (int y = 0; y < view.height; ++y) {
            for (int x = 0; x < view.width; ++x) {
                const Vec3d d = view.rayDirection({x + 0.5, y + 0.5});
                if (d.x() > 1e-7) continue;
                ++parallel;
                EXPECT_TRUE(film.holes[std::size_t(y) * view.width + x])
                    << method << " " << x << "," << y << " d.x " << d.x();
            }
        }
        EXPECT_GE(parallel, std::size_t(17 * 21));  // the middle column and the left half
        const Truth truth = truthOf(scene, view);
        // Seen this obliquely, hardly any pixel is away from a 5 % depth step: judge them all.
        const DepthAgreement a =
            depthAgreement(method, film, truth.depth, toleranceOf(method).depth, true);
        EXPECT_GT(a.covered, 0u) << centre.transpose();
        EXPECT_GE(a.fraction(), toleranceOf(method).within) << centre.transpose() << ": " << a;
    }
}

// rho = 0: the camera's weight is exactly 1 whatever the line and radius, tiny radii included.
TEST(HardCases, DiskWindowAtTheCameraCentreWeighsOne) {
    const Vec3d C(0.1, -0.2, 0.3), a = Vec3d(1, -1, 0.5).normalized();
    std::mt19937 rng(5);
    std::normal_distribution<double> n(0, 1);
    for (int i = 0; i < 200; ++i) {
        Vec3d d(n(rng), n(rng), n(rng));
        if (d.dot(a) <= 1e-3 * d.norm()) d = -d;
        if (d.dot(a) <= 1e-3 * d.norm()) continue;
        for (const double radius : {0.0, 1e-12, 0.1, 1e9}) {
            for (const Falloff f : {Falloff::Gaussian, Falloff::Linear}) {
                EXPECT_EQ(DiskWindow({f, radius}).weight(C, d, C, a), 1.0);
                EXPECT_EQ(DiskWindow({f, radius})
                              .weight(Vec3f(C.cast<float>()), Vec3f(d.cast<float>()),
                                      Vec3f(C.cast<float>()), Vec3f(a.cast<float>())),
                          1.0f);
            }
        }
    }
}

// The ray renderer's per-view form of the window (the terms of one camera and one virtual centre
// evaluated once) weighs every unit direction as the line-by-line form does, for oriented and
// omnidirectional cameras, lines that miss the plane included.
TEST(HardCases, DiskWindowFromAFixedCentreWeighsAsLineByLine) {
    std::mt19937 rng(9);
    std::normal_distribution<float> n(0, 1);
    for (int i = 0; i < 2000; ++i) {
        const Vec3f O(n(rng), n(rng), n(rng)), C = O + 0.5f * Vec3f(n(rng), n(rng), n(rng));
        const Vec3f a =
            i % 5 == 0 ? Vec3f(Vec3f::Zero()) : Vec3f(n(rng), n(rng), n(rng)).normalized();
        const WindowFromCentre window(O, C, a);
        const Vec3f d = Vec3f(n(rng), n(rng), n(rng)).normalized();
        const float rho = windowDistance(O, d, C, a);
        if (std::isinf(rho)) {
            EXPECT_TRUE(std::isinf(window.squaredDistance(d)));
        } else {
            EXPECT_NEAR(std::sqrt(window.squaredDistance(d)), rho, 1e-5f * (1 + rho));
        }
        for (const Falloff f : {Falloff::Gaussian, Falloff::Linear}) {
            const DiskWindow disk{f, 0.6};
            if (std::abs(rho - 0.6f) < 1e-4f) continue;  // on the rim either may round to 0
            EXPECT_NEAR(disk.weightOfSquared(window.squaredDistance(d)), disk.weight(O, d, C, a),
                        1e-5f)
                << i;
        }
    }
}

// The batched windows give each window's own squared distance (to the last bits: the same
// operations in the same order), planar and omnidirectional mixed, lines against a camera's way
// included.
TEST(HardCases, BatchedWindowsEqualEachWindowExactly) {
    std::mt19937 rng(11);
    std::normal_distribution<float> n(0, 1);
    const Vec3f O(n(rng), n(rng), n(rng));
    std::vector<WindowFromCentre> windows;
    WindowsFromCentre batch;
    for (int i = 0; i < 23; ++i) {
        const Vec3f C = O + 0.5f * Vec3f(n(rng), n(rng), n(rng));
        const Vec3f a =
            i % 7 == 3 ? Vec3f(Vec3f::Zero()) : Vec3f(n(rng), n(rng), n(rng)).normalized();
        windows.emplace_back(O, C, a);
        batch.add(windows.back());
    }
    ASSERT_EQ(batch.size(), windows.size());
    std::vector<float> out(windows.size());
    int inside = 0, against = 0;
    for (int k = 0; k < 500; ++k) {
        const Vec3f d = Vec3f(n(rng), n(rng), n(rng)).normalized();
        batch.squaredDistances(d, out.data());
        for (std::size_t i = 0; i < windows.size(); ++i) {
            const float expected = windows[i].squaredDistance(d);
            if (std::isinf(expected)) {
                EXPECT_TRUE(std::isinf(out[i])) << "window " << i;
            } else {
                EXPECT_FLOAT_EQ(out[i], expected) << "window " << i;
            }
            inside += expected < 0.36f;
            against += std::isinf(expected);
        }
    }
    // Both kinds of line occur.
    EXPECT_GT(inside, 100);
    EXPECT_GT(against, 1000);
    batch.clear();
    EXPECT_EQ(batch.size(), 0u);
}

// The cones the ray renderer culls tiles with hold every ray of the tile, across the seam and
// at the poles (angles within 1e-9 rad).
TEST(HardCases, EquirectangularTileConesHoldTheirRays) {
    for (const Resolution size : {Resolution{64, 32}, {48, 24}, {20, 10}}) {
        const Camera view = fullSphere(size.width, size.height, Vec3d::Zero(), -70);
        for (const int tile : {4, 8, 16}) {
            for (int y0 = 0; y0 < view.height; y0 += tile) {
                for (int x0 = 0; x0 < view.width; x0 += tile) {
                    const int x1 = std::min(x0 + tile, view.width);
                    const int y1 = std::min(y0 + tile, view.height);
                    const ViewCone cone = pixelRegionCone(view, x0, y0, x1, y1);
                    for (int y = y0; y < y1; ++y) {
                        for (int x = x0; x < x1; ++x) {
                            const Vec3d d = view.rayDirection({x + 0.5, y + 0.5});
                            const double angle = std::acos(std::clamp(d.dot(cone.axis), -1.0, 1.0));
                            EXPECT_LE(angle, cone.half_angle + 1e-9)
                                << size.width << "x" << size.height << " tile " << tile << " at "
                                << x << "," << y;
                        }
                    }
                }
            }
        }
    }
}

// Radii from 1e-9 m to 1e30 m, both fall-offs. Tiny radii: a view at an input's pose renders
// that camera alone (the usual tolerances), a view on the rig's plane 1.5 cm from every camera
// is all holes. Huge radii: every camera weighs ≈ 1, films finite, usual tolerances.
TEST_P(BothRenderers, ExtremeDiskRadii) {
    const std::string method = GetParam();
    const PanelRig panel;
    const LightField& lf = panel.lf;
    const Camera at_input = panel.atCentreInput();
    const Camera on_plane = perspectiveView(cameraSettings(40, 40, 80), {0, 0.013, 0.007}, {});
    const Camera elsewhere =
        perspectiveView(cameraSettings(40, 40, 80), {0.03, -0.02, 0.01}, {7, 4, 2});
    const Truth truth_at = truthOf(panel.scene, at_input);
    const Truth truth_elsewhere = truthOf(panel.scene, elsewhere);
    for (const Falloff falloff : {Falloff::Gaussian, Falloff::Linear}) {
        for (const double radius : {1e-9, 1e-3}) {
            const BlendSettings blend = blendFor(lf, {}, falloff, radius);
            const Film own = renderWith(method, lf, at_input, blend);
            ASSERT_TRUE(filmIsSane(own, rayWeightBound(method, lf)));
            expectMatchesTruth(method, own, truth_at, "tiny radius at v004", toleranceOf(method));
            const Film none = renderWith(method, lf, on_plane, blend);
            ASSERT_TRUE(filmIsSane(none));
            EXPECT_EQ(none.holeFraction(), 1.0) << method << " radius " << radius;
        }
        for (const double radius : {1e3, 1e9, 1e30}) {
            const BlendSettings blend = blendFor(lf, {}, falloff, radius);
            const Film film = renderWith(method, lf, elsewhere, blend);
            ASSERT_TRUE(filmIsSane(film, rayWeightBound(method, lf))) << radius;
            Tolerance tol = toleranceOf(method);
            tol.psnr -= 4;  // an unweighted mean of all cameras blurs a little
            expectMatchesTruth(method, film, truth_elsewhere, "radius " + std::to_string(radius),
                               tol);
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
