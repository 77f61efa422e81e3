// Numerical hard cases of both renderers, each with a stated tolerance: lines parallel to an
// input camera's plane, virtual cameras at or on an input camera, grazing surfaces, depth from
// 0.1 m to 1 km, a rig 10 km from the origin, gimbal lock, a single camera, tiny images,
// anisotropic and off-centre intrinsics, equirectangular seams and poles, non-finite depth,
// duplicated cameras and extreme disk radii. Then determinism (thread count, input order) and
// the scene memory budget of `odibr render`. docs/hard-cases.md lists them.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>

#include "odibr/camera_convert.h"
#include "odibr/camera_json.h"
#include "odibr/depth_codec.h"
#include "odibr/image_io.h"
#include "odibr/lightfield.h"
#include "odibr/metrics.h"
#include "odibr/rig.h"
#include "odibr/synth.h"
#include "ray/ray_renderer.h"
#include "ray/surfels.h"
#include "test_support.h"
#include "warp/forward_warper.h"

namespace odibr {
namespace {

namespace fs = std::filesystem;
using test::runOdibr;
using test::ScratchDir;
using test::synthLightField;

// ---- Scenes, light fields and renders -------------------------------------------------------

Texture noiseTexture(const Vec3d& a, const Vec3d& b, double period) {
    Texture t;
    t.pattern = Texture::Pattern::Noise;
    t.a = a, t.b = b, t.period = period, t.octaves = 3;
    return t;
}

// The smooth plane 2 m ahead (+X) with a ball in front of it: one depth edge, smooth colour.
SynthScene planeAndBall() {
    SynthScene scene = makeScene("plane");
    scene.objects.push_back({"ball",
                             Sphere{Vec3d(1.3, 0.2, -0.1), 0.25},
                             {noiseTexture({0.9, 0.3, 0.3}, {0.2, 0.8, 0.4}, 0.1), 0}});
    return scene;
}

// The same plane with a tilted panel in front of it: flat surfaces only (where surfel hits are
// exact), and an occlusion edge.
SynthScene planeAndPanel() {
    SynthScene scene = makeScene("plane");
    scene.objects.push_back({"panel",
                             Quad{Vec3d(1.2, 0.45, -0.35), Vec3d(0.25, -0.7, 0), Vec3d(0, 0, 0.6)},
                             {noiseTexture({0.9, 0.3, 0.3}, {0.2, 0.8, 0.4}, 0.1), 0}});
    return scene;
}

CameraSettings cameraSettings(int width, int height, double fov_deg = 90) {
    CameraSettings s;
    s.width = width, s.height = height, s.fov_deg = fov_deg;
    return s;
}

// 3 × 3 cameras in the world Y–Z plane at x = 0, looking along +X; v004 is the centre one.
std::vector<Camera> frontRig(const CameraSettings& settings, double spacing = 0.1) {
    return makeRig(parseRigSpec("plane:3:3:" + std::to_string(spacing)), settings);
}

Camera perspectiveView(const CameraSettings& settings, const Vec3d& centre,
                       const YawPitchRoll& angles) {
    return makeCamera(settings, "view", centre, worldFromCameraFromMpeg(angles));
}

struct Truth {
    Image color, depth;
};
Truth truthOf(const SynthScene& scene, const Camera& view) {
    Truth t;
    renderView(scene, view, 2, t.color, t.depth);
    return t;
}

BlendSettings blendFor(const LightField& lf, const std::vector<Camera>& views,
                       Falloff falloff = Falloff::Gaussian, double radius = 0) {
    BlendSettings blend;
    blend.window.falloff = falloff;
    blend.window.radius =
        radius > 0 ? radius : chooseAutoRadius(lf.cameras(), views, falloff).radius;
    return blend;
}

Film renderWith(const std::string& method, const LightField& lf, const Camera& view,
                const BlendSettings& blend) {
    return test::rendererFor(method, lf, blend)->render(view);
}

Film renderAuto(const std::string& method, const LightField& lf, const Camera& view) {
    return renderWith(method, lf, view, blendFor(lf, {view}));
}

// Every sample of a film is a finite number >= 0; a hole has no colour, depth or weight and
// every other pixel has positive depth and weight, at most `max_weight` (each window weight is
// at most 1, so the ray renderer's sum is at most the number of inputs).
::testing::AssertionResult filmIsSane(const Film& film,
                                      double max_weight = std::numeric_limits<double>::infinity()) {
    const auto finite = [](float v) { return std::isfinite(v) && v >= 0; };
    for (std::size_t p = 0; p < film.holes.size(); ++p) {
        const float* rgb = &film.rgb.pixels[3 * p];
        const float z = film.depth.pixels[p], w = film.weight.pixels[p];
        const std::string where = "pixel " + std::to_string(p % film.width()) + "," +
                                  std::to_string(p / film.width()) + ": ";
        if (!finite(rgb[0]) || !finite(rgb[1]) || !finite(rgb[2]) || !finite(z) || !finite(w)) {
            return ::testing::AssertionFailure()
                   << where << "rgb " << rgb[0] << " " << rgb[1] << " " << rgb[2] << " depth " << z
                   << " weight " << w;
        }
        if (film.holes[p] && (z != 0 || w != 0 || rgb[0] + rgb[1] + rgb[2] != 0)) {
            return ::testing::AssertionFailure() << where << "a hole with data";
        }
        if (!film.holes[p] && (!(z > 0) || !(w > 0) || w > max_weight)) {
            return ::testing::AssertionFailure() << where << "depth " << z << " weight " << w
                                                 << " (at most " << max_weight << ")";
        }
    }
    return ::testing::AssertionSuccess();
}

double rayWeightBound(const std::string& method, const LightField& lf) {
    return method == "ray" ? double(lf.views.size()) : std::numeric_limits<double>::infinity();
}

// The largest relative depth change from pixel p to its 8-neighbours in a depth image; +inf
// beside a pixel without depth.
double neighbourChange(const Image& depth, std::size_t p) {
    const int x = int(p % depth.width), y = int(p / depth.width);
    const double z = depth.pixels[p];
    double change = 0;
    for (int ny = std::max(0, y - 1); ny <= std::min(depth.height - 1, y + 1); ++ny) {
        for (int nx = std::max(0, x - 1); nx <= std::min(depth.width - 1, x + 1); ++nx) {
            const double zn = depth.at(nx, ny);
            if (zn == 0) return std::numeric_limits<double>::infinity();
            change = std::max(change, std::abs(zn - z) / z);
        }
    }
    return change;
}

// Depth edges of the truth (some 8-neighbour missing or on another surface, by the renderers'
// own 5 % rule) are where disocclusion and silhouettes decide; the numerical cases are judged
// on the pixels away from them.
bool interior(const Image& truth_depth, std::size_t p) {
    return truth_depth.pixels[p] > 0 && neighbourChange(truth_depth, p) <= 0.05;
}

// Interior pixels of the truth, how many the film covers, and how many lie within tolerance.
struct DepthAgreement {
    std::size_t truth_pixels = 0, covered = 0, within = 0;
    double worst = 0;

    [[nodiscard]] double fraction() const { return covered ? double(within) / covered : 0.0; }
    [[nodiscard]] double coverage() const {
        return truth_pixels ? double(covered) / truth_pixels : 0.0;
    }
};

// `tolerance(p)` is the largest relative error allowed at pixel p; `all_pixels` judges every
// pixel with truth, not only the interior ones.
DepthAgreement depthAgreement(const Film& film, const Image& truth,
                              const std::function<double(std::size_t)>& tolerance,
                              bool all_pixels = false) {
    DepthAgreement a;
    for (std::size_t p = 0; p < film.holes.size(); ++p) {
        if (all_pixels ? truth.pixels[p] == 0 : !interior(truth, p)) continue;
        ++a.truth_pixels;
        if (film.holes[p]) continue;
        ++a.covered;
        const double e = std::abs(double(film.depth.pixels[p]) - truth.pixels[p]) / truth.pixels[p];
        a.worst = std::max(a.worst, e);
        a.within += e <= tolerance(p);
    }
    return a;
}

std::ostream& operator<<(std::ostream& out, const DepthAgreement& a) {
    return out << a.within << " of " << a.covered << " covered pixels within tolerance (of "
               << a.truth_pixels << " interior pixels), worst " << a.worst;
}

double psnrAgainst(const Film& film, const Image& linear_reference) {
    return psnr8(srgbEncoded(film.rgb), srgbEncoded(linear_reference), film.holes);
}

// Tolerances shared by most cases: relative depth error, share of covered interior pixels
// within it, largest share of interior pixels left as holes, and smallest PSNR (dB) of each
// renderer against exact truth. The forward warper splats each input pixel's own depth, so it
// may also be off by the depth change to a neighbouring pixel.
struct Tolerance {
    double depth, within, holes, psnr;
};
Tolerance toleranceOf(const std::string& method) {
    return method == "ray" ? Tolerance{1e-4, 0.99, 0.03, 38} : Tolerance{2e-3, 0.98, 0.03, 32};
}

DepthAgreement depthAgreement(const std::string& method, const Film& film, const Image& truth,
                              double tolerance, bool all_pixels = false) {
    return depthAgreement(
        film, truth,
        [&](std::size_t p) {
            return tolerance + (method == "warp" ? neighbourChange(truth, p) : 0.0);
        },
        all_pixels);
}

// Checks a film against exact truth with the method's tolerances.
void expectMatchesTruth(const std::string& method, const Film& film, const Truth& truth,
                        const std::string& label, const Tolerance& tol) {
    const DepthAgreement a = depthAgreement(method, film, truth.depth, tol.depth);
    EXPECT_GE(a.fraction(), tol.within) << method << " " << label << ": " << a;
    EXPECT_GE(a.coverage(), 1 - tol.holes) << method << " " << label << ": " << a;
    EXPECT_GE(psnrAgainst(film, truth.color), tol.psnr) << method << " " << label;
}

class BothRenderers : public ::testing::TestWithParam<std::string> {};

// ---- Lines parallel to an input camera's plane ----------------------------------------------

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

// ---- The virtual camera at an input camera's centre and on its plane --------------------------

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

// The view at the centre input's exact pose, and at its centre turned away from its axis.
TEST_P(BothRenderers, ViewAtAnInputCentre) {
    const std::string method = GetParam();
    const SynthScene scene = planeAndPanel();
    const std::vector<Camera> rig = frontRig(cameraSettings(40, 40));
    const LightField lf = synthLightField(scene, rig);
    Camera same_pose = rig[4];
    same_pose.name = "view";
    const Camera turned = perspectiveView(cameraSettings(40, 40, 60), rig[4].C, {12, -8, 5});
    for (const Camera& view : {same_pose, turned}) {
        const Film film = renderAuto(method, lf, view);
        ASSERT_TRUE(filmIsSane(film, rayWeightBound(method, lf)));
        expectMatchesTruth(method, film, truthOf(scene, view), method + " at v004",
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

// ---- Grazing surfaces --------------------------------------------------------------------------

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

// Where the four corner rays of pixel (x, y) meet a plane through p (camera frame).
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

// No surfel's radius exceeds max_stretch × its camera-facing footprint (within float
// rounding, 1e-5 relative), and the cap is what bounds the farthest rows' discs.
TEST(HardCases, GrazingSurfelsStayWithinTheRadiusCap) {
    const SynthScene scene = grazingFloor(300);
    const Camera cam = perspectiveView(cameraSettings(48, 48), Vec3d::Zero(), {0, 0, 0});
    const LightField lf = synthLightField(scene, {cam}, 1);
    const SurfelSettings settings;
    const SurfelSet surfels = buildSurfels(lf.views[0], Vec3d::Zero(), settings);
    ASSERT_GT(surfels.size(), 48u * 20);
    const Vec3d floor_normal = cam.R_wc.transpose() * Vec3d::UnitZ();
    std::size_t capped = 0;
    for (std::size_t i = 0; i < surfels.size(); ++i) {
        // A surfel's centre is its pixel's centre unprojected.
        const Vec3d world = surfels.centre(i).cast<double>() + surfels.origin;
        const auto projected = cam.project(world);
        ASSERT_TRUE(projected.has_value());
        const int x = int(projected->pixel.x()), y = int(projected->pixel.y());
        const Vec3d p = cam.toCamera(world);
        const double facing = footprintCircumradius(cam, x, y, p, -p.normalized());
        const double cap = settings.max_stretch * facing;
        const double radius = surfels.radius(i);
        ASSERT_TRUE(std::isfinite(radius) && radius > 0) << x << "," << y;
        EXPECT_LE(radius, cap * (1 + 1e-5)) << x << "," << y;
        capped += footprintCircumradius(cam, x, y, p, floor_normal) > 1.01 * cap;
    }
    EXPECT_GT(capped, 48u) << "the cap binds on the rows near the horizon";
}

// Rendering the grazing floor: no disc stands in front of the true surface by more than the
// depth step to a neighbouring pixel (or 5 %, where that is smaller) on more than 0.5 % of the
// covered pixels. Where rows differ by more than the 5 % edge threshold the floor counts as
// depth edges and its discs face their cameras, so only that far may they reach.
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

// ---- Depth from 0.1 m to 1 km ---------------------------------------------------------------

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

// ---- A rig 10 km from the world origin -------------------------------------------------------

const Vec3d kFarAway(8000, -5000, 3400);  // 10.03 km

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

// Camera positions 10 km out survive the JSON round trip to 1e-9 m.
TEST(HardCases, CameraJsonKeepsPositionsTenKilometresOut) {
    CameraList list;
    CameraEntry entry;
    entry.camera = makeCamera(cameraSettings(8, 8), "far", kFarAway + Vec3d(1.23456789e-4, 0, 0),
                              worldFromCameraFromMpeg({33.3, -12.1, 5.7}));
    list.cameras.push_back(entry);
    const CameraList back = parseCameraList(cameraListText(list), "far.json");
    EXPECT_LE((back.cameras[0].camera.C - entry.camera.C).norm(), 1e-9);
    EXPECT_LE((back.cameras[0].camera.R_wc - entry.camera.R_wc).cwiseAbs().maxCoeff(), 1e-12);
}

// ---- Gimbal lock -----------------------------------------------------------------------------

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

// ---- Degenerate rigs and images -------------------------------------------------------------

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

// ---- Equirectangular seams and poles ----------------------------------------------------------

Camera fullSphere(int width, int height, const Vec3d& centre, double yaw_deg,
                  const std::string& name = "erp") {
    CameraSettings s;
    s.projection = Projection::Equirectangular;
    s.width = width, s.height = height;
    return makeCamera(s, name, centre, worldFromCameraFromMpeg({yaw_deg, 0, 0}));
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

// ---- Non-finite depth ------------------------------------------------------------------------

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

// ---- Duplicated cameras -------------------------------------------------------------------------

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

// ---- Very small and very large disk radii ------------------------------------------------------

// Radii from 1e-9 m to 1e30 m, both fall-offs. Tiny radii: a view at an input's pose renders
// that camera alone (the usual tolerances), a view on the rig's plane 1.5 cm from every camera
// is all holes. Huge radii: every camera weighs ≈ 1, films finite, usual tolerances.
TEST_P(BothRenderers, ExtremeDiskRadii) {
    const std::string method = GetParam();
    const SynthScene scene = planeAndPanel();
    const std::vector<Camera> rig = frontRig(cameraSettings(40, 40));
    const LightField lf = synthLightField(scene, rig);
    Camera at_input = rig[4];
    at_input.name = "view";
    const Camera on_plane = perspectiveView(cameraSettings(40, 40, 80), {0, 0.013, 0.007}, {});
    const Camera elsewhere =
        perspectiveView(cameraSettings(40, 40, 80), {0.03, -0.02, 0.01}, {7, 4, 2});
    const Truth truth_at = truthOf(scene, at_input), truth_elsewhere = truthOf(scene, elsewhere);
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

INSTANTIATE_TEST_SUITE_P(HardCases, BothRenderers, ::testing::Values("ray", "warp"),
                         [](const auto& info) { return info.param; });

// ---- Determinism -------------------------------------------------------------------------------

// A light field on disk with two views: one at the centre of the symmetric rig (exact weight
// ties between cameras) and one off it.
struct DiskLightField {
    ScratchDir dir{"determinism"};
    fs::path inputs = dir / "lf", views = dir / "views.json";

    explicit DiskLightField(const std::vector<Camera>& view_cameras = defaultViews()) {
        writeSyntheticViews(planeAndBall(), frontRig(cameraSettings(32, 32)), 1, inputs, "lf");
        CameraList list;
        for (const Camera& c : view_cameras) {
            CameraEntry entry;
            entry.camera = c;
            list.cameras.push_back(entry);
        }
        writeCameraList(views, list);
    }

    static std::vector<Camera> defaultViews() {
        const CameraSettings s = cameraSettings(32, 32, 80);
        return {makeCamera(s, "centre", Vec3d::Zero(), worldFromCameraFromMpeg({})),
                makeCamera(s, "off", {0.03, -0.02, 0.01}, worldFromCameraFromMpeg({7, 4, 2}))};
    }

    // The input camera list in another order, as a JSON file beside the images.
    fs::path shuffled(unsigned seed) const {
        CameraList list = readCameraList(inputs / "cameras.json");
        std::mt19937 rng(seed);
        std::shuffle(list.cameras.begin(), list.cameras.end(), rng);
        const fs::path file = inputs / ("shuffled" + std::to_string(seed) + ".json");
        writeCameraList(file, list);
        return file;
    }
};

// The bytes of every file a render writes per view.
std::vector<std::string> viewFiles(const fs::path& out, const std::vector<std::string>& names) {
    std::vector<std::string> bytes;
    for (const std::string& name : names) {
        const FilmFiles files = filmFilesOf(name);
        for (const std::string& f : {files.color, files.depth, files.holes}) {
            EXPECT_TRUE(fs::exists(out / f)) << out / f;
            bytes.push_back(test::readText(out / f));
        }
    }
    return bytes;
}

const std::vector<std::string> kViewNames = {"centre", "off"};

std::string renderCommand(const fs::path& inputs, const fs::path& views, const fs::path& out,
                          const std::string& method, const std::string& extra = "") {
    return "render " + inputs.string() + " --views " + views.string() + " --out " + out.string() +
           " --method " + method + " " + extra;
}

class Determinism : public ::testing::TestWithParam<std::string> {};

// --threads 1, 2 and 8 write byte-identical colour, depth and hole files.
TEST_P(Determinism, ByteIdenticalForOneTwoAndEightThreads) {
    const std::string method = GetParam();
    const DiskLightField lf;
    std::vector<std::vector<std::string>> outputs;
    for (const int threads : {1, 2, 8}) {
        const fs::path out = lf.dir / ("out" + std::to_string(threads));
        const auto r = runOdibr(renderCommand(lf.inputs, lf.views, out, method,
                                              "--threads " + std::to_string(threads)));
        ASSERT_EQ(r.exit_code, 0) << r.err;
        outputs.push_back(viewFiles(out, kViewNames));
    }
    for (std::size_t k = 1; k < outputs.size(); ++k) {
        EXPECT_TRUE(outputs[k] == outputs[0]) << method << " run " << k;
    }
}

// Shuffled cameras.json files and --inputs in any order write byte-identical files.
TEST_P(Determinism, ByteIdenticalForAnyInputOrder) {
    const std::string method = GetParam();
    const DiskLightField lf;
    const auto render = [&](const fs::path& inputs, const std::string& name,
                            const std::string& extra = "") {
        const fs::path out = lf.dir / name;
        const auto r = runOdibr(renderCommand(inputs, lf.views, out, method, extra));
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return viewFiles(out, kViewNames);
    };
    const auto reference = render(lf.inputs, "in_order");
    for (const unsigned seed : {1u, 2u, 3u}) {
        EXPECT_TRUE(render(lf.shuffled(seed), "shuffled" + std::to_string(seed)) == reference)
            << method << " shuffle " << seed;
    }
    const auto subset = render(lf.inputs, "subset", "--inputs v000,v004,v008,v002");
    EXPECT_TRUE(render(lf.shuffled(4), "subset_shuffled", "--inputs v008,v002,v004,v000") == subset)
        << method;
}

// In memory too: any permutation of the views of a light field renders the same bytes, with
// tied weights (the view at the rig's centre) and without.
TEST_P(Determinism, ShuffledLightFieldInMemory) {
    const std::string method = GetParam();
    const LightField lf = synthLightField(planeAndBall(), frontRig(cameraSettings(32, 32)), 1);
    std::mt19937 rng(17);
    for (const Camera& view : DiskLightField::defaultViews()) {
        const Film reference = renderAuto(method, lf, view);
        for (int trial = 0; trial < 3; ++trial) {
            LightField shuffled = lf;
            std::shuffle(shuffled.views.begin(), shuffled.views.end(), rng);
            const Film film = renderAuto(method, shuffled, view);
            EXPECT_EQ(film.rgb.pixels, reference.rgb.pixels) << method << " " << view.name;
            EXPECT_EQ(film.depth.pixels, reference.depth.pixels) << method << " " << view.name;
            EXPECT_EQ(film.holes, reference.holes) << method << " " << view.name;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(HardCases, Determinism, ::testing::Values("ray", "warp"),
                         [](const auto& info) { return info.param; });

// ---- The scene memory budget -------------------------------------------------------------------

// Views beside three different cameras of the rig, each needing only the scenes of the
// cameras whose disks it can look through.
std::vector<Camera> viewsBesideCameras(const std::vector<int>& cameras) {
    const std::vector<Camera> rig = frontRig(cameraSettings(32, 32));
    std::vector<Camera> views;
    for (int c : cameras) {
        views.push_back(makeCamera(
            cameraSettings(32, 32, 60), "beside" + std::to_string(views.size()),
            rig[c].C + Vec3d(0.001, 0.002, -0.001), worldFromCameraFromMpeg({2, -1, 0})));
    }
    return views;
}

constexpr double kSmallRadius = 0.03;  // well below the 0.1 m spacing

nlohmann::json reportOf(const fs::path& out) {
    return nlohmann::json::parse(test::readText(out / "report.json"));
}

// A budget below what one view needs: exit status 2, one message naming the budget and the
// amount needed, and no output folder at all, even when an earlier view would fit.
TEST(HardCasesMemory, TooSmallBudgetRefusesAndWritesNothing) {
    std::vector<Camera> views = viewsBesideCameras({0});
    views.push_back(
        makeCamera(cameraSettings(32, 32), "wide", Vec3d(-0.3, 0, 0), worldFromCameraFromMpeg({})));
    const DiskLightField lf(views);
    RaySettings settings;
    settings.blend.window.radius = kSmallRadius;
    const RayRenderer renderer(std::make_shared<const LightField>(loadLightField(lf.inputs)),
                               settings);
    const std::size_t first = renderer.sceneBytesFor(views[0]);
    const std::size_t wide = renderer.sceneBytesFor(views[1]);
    ASSERT_GT(wide, first);
    // 1 KiB fits no view; `first` bytes fit the first view but not the second.
    for (const auto& [budget, needed] :
         {std::pair{std::string("1K"), first}, std::pair{std::to_string(first), wide}}) {
        const fs::path out = lf.dir / ("out" + budget);
        const auto r = runOdibr(
            renderCommand(lf.inputs, lf.views, out, "ray",
                          "--radius " + std::to_string(kSmallRadius) + " --max-memory " + budget));
        EXPECT_EQ(r.exit_code, 2) << r.err;
        EXPECT_NE(r.err.find("--max-memory"), std::string::npos) << r.err;
        EXPECT_NE(r.err.find("needs " + std::to_string(needed) + " bytes"), std::string::npos)
            << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_FALSE(fs::exists(out)) << budget;
    }
}

// A budget that holds any one view's scenes but not all of them: scenes are evicted and
// rebuilt (peak within the budget) and the files are byte-identical to an unlimited render.
TEST(HardCasesMemory, BudgetBelowAllScenesEvictsAndRendersTheSameBytes) {
    std::vector<Camera> views = viewsBesideCameras({0, 4, 8, 0});
    views.back().name = "again";
    const DiskLightField lf(views);
    RaySettings settings;
    settings.blend.window.radius = kSmallRadius;
    const RayRenderer renderer(std::make_shared<const LightField>(loadLightField(lf.inputs)),
                               settings);
    std::size_t largest = 0, total = 0;
    for (std::size_t k = 0; k < 3; ++k) {
        largest = std::max(largest, renderer.sceneBytesFor(views[k]));
        total += renderer.sceneBytesFor(views[k]);
    }
    const std::size_t budget = largest + largest / 2;
    ASSERT_LT(budget, total);

    const std::string radius = "--radius " + std::to_string(kSmallRadius);
    const fs::path unlimited = lf.dir / "unlimited", bounded = lf.dir / "bounded";
    auto r = runOdibr(renderCommand(lf.inputs, lf.views, unlimited, "ray", radius));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = runOdibr(renderCommand(lf.inputs, lf.views, bounded, "ray",
                               radius + " --max-memory " + std::to_string(budget)));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::vector<std::string> names;
    for (const Camera& v : views) names.push_back(v.name);
    EXPECT_TRUE(viewFiles(bounded, names) == viewFiles(unlimited, names));
    const nlohmann::json free_run = reportOf(unlimited)["ray"], tight = reportOf(bounded)["ray"];
    EXPECT_EQ(free_run["scene_builds"].get<std::size_t>(), 3u);
    EXPECT_EQ(tight["scene_builds"].get<std::size_t>(), 4u);  // the first view's again
    EXPECT_LE(tight["scene_bytes_peak"].get<std::size_t>(), budget);
}

}  // namespace
}  // namespace odibr
