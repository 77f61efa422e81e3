// odibr blender: odibr's camera model against Cycles' own rays and projection, depth maps against
// the scene's exact planes, odibr's render against Blender's, and the capture as a job (resume,
// shards, refusals). The tests that run Blender skip where it is not installed.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "capture/child_process.h"
#include "odibr/blender_capture.h"
#include "odibr/camera_json.h"
#include "odibr/error.h"
#include "odibr/image_io.h"
#include "odibr/lightfield.h"
#include "odibr/rig.h"
#include "test_support.h"

namespace odibr {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kBlenderScripts = fs::path(ODIBR_SOURCE_DIR) / "python" / "blender";

#define ODIBR_REQUIRE_BLENDER() \
    if (!findProgram("blender")) GTEST_SKIP() << "Blender is absent (scripts/install-deps.sh)"

Camera perspective(const std::string& name, const Vec3d& centre, const Vec3d& target, double fov,
                   int width, int height) {
    CameraSettings settings;
    settings.width = width;
    settings.height = height;
    settings.fov_deg = fov;
    return makeCamera(settings, name, centre, rotationLookingAlong(target - centre));
}

Camera panorama(const std::string& name, const Vec3d& centre, const Vec3d& axis, int width,
                int height) {
    CameraSettings settings;
    settings.projection = Projection::Equirectangular;
    settings.width = width;
    settings.height = height;
    return makeCamera(settings, name, centre, rotationLookingAlong(axis));
}

// The cameras whose conventions are checked: centred and off-centre perspective, full and
// partial equirectangular, each at its own position and orientation inside the scene's room.
std::vector<Camera> conventionCameras() {
    std::vector<Camera> cameras;
    cameras.push_back(perspective("persp_centred", {0.3, -0.2, 0.1}, {2.2, 1.4, -0.2}, 90, 64, 48));
    Camera offcentre =
        perspective("persp_offcentre", {-0.2, 0.1, -0.3}, {2, -1.2, -0.6}, 100, 64, 48);
    offcentre.cx = 18.5;
    offcentre.cy = 31.25;
    cameras.push_back(offcentre);
    cameras.push_back(panorama("erp_full", {0.1, 0.2, 0.3}, {0.8, 0.5, 0.2}, 64, 32));
    Camera part = panorama("erp_part", {-0.3, -0.1, 0}, {1, 1, 0.2}, 48, 36);
    part.hor_min_deg = -60;
    part.hor_max_deg = 120;
    part.ver_min_deg = -45;
    part.ver_max_deg = 90;
    cameras.push_back(part);
    return cameras;
}

// Samples per pixel of the suite's light field (64² cameras: about 0.1 s each).
constexpr int kSamples = 48;

struct Plane {
    Vec3d point, normal;
};

// The example scene (animated), a light field of it with the convention cameras and the centre
// views as gt, and Blender's own passes of the convention cameras; made once for the suite.
class BlenderCapture : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        if (!findProgram("blender")) return;
        s_dir = std::make_unique<test::ScratchDir>("blender-capture");
        const fs::path& dir = s_dir->path();
        s_scene = dir / "scene.blend";
        if (!test::buildExampleScene(s_scene, "--animate")) {
            s_failure = "the example scene failed: " + s_scene.string() + ".log";
            return;
        }
        CameraSettings settings;
        settings.width = settings.height = 64;
        BlenderCaptureOptions o;
        o.scene = s_scene;
        o.out = dir / "lf";
        o.rig = makeRig(parseRigSpec("icosphere:2:0.4"), settings);
        o.gt = conventionCameras();
        for (const Camera& c : gtViews("centre", o.rig, settings)) o.gt.push_back(c);
        o.samples = kSamples;
        try {
            s_stats = captureWithBlender(o);
        } catch (const std::exception& e) {
            s_failure = std::string("capture failed: ") + e.what();
            return;
        }
        json probe = {{"module_dir", kBlenderScripts.string()},
                      {"scene", s_scene.string()},
                      {"out", (dir / "probe").string()},
                      {"cameras", json::array()}};
        for (const Camera& c : conventionCameras()) {
            probe["cameras"].push_back(
                {{"name", c.name}, {"camera", json::parse(blenderCameraJson(c))}});
        }
        fs::create_directories(dir / "probe");
        test::writeText(dir / "probe.json", probe.dump());
        if (!test::runBlenderScript(fs::path(ODIBR_SOURCE_DIR) / "tests" / "blender" / "probe.py",
                                    (dir / "probe.json").string(), dir / "probe.log")) {
            s_failure = "the probe failed: " + (dir / "probe.log").string();
        }
    }
    static void TearDownTestSuite() { s_dir.reset(); }

    void SetUp() override {
        ODIBR_REQUIRE_BLENDER();
        ASSERT_TRUE(s_failure.empty()) << s_failure;
    }

    // Blender's passes of a convention camera: channel `suffix` ("Position.X") of pixel p.
    struct Passes {
        StoredImage stored;
        float at(std::size_t p, const std::string& suffix) const {
            const int c = channelEndingWith(stored, suffix);
            if (c < 0) ADD_FAILURE() << "no channel " << suffix;
            return c < 0 ? 0
                         : stored.image
                               .pixels[p * std::size_t(stored.image.channels) + std::size_t(c)];
        }
    };
    static Passes passesOf(const Camera& camera) {
        return {readImageFile(s_dir->path() / "probe" / (camera.name + ".exr"))};
    }
    static std::map<int, Plane> planes() {
        std::map<int, Plane> result;
        const json j = json::parse(test::readText(s_dir->path() / "scene.planes.json"));
        for (const auto& p : j["planes"]) {
            result[p["index"].get<int>()] = {
                Vec3d(p["point"][0], p["point"][1], p["point"][2]),
                Vec3d(p["normal"][0], p["normal"][1], p["normal"][2]).normalized()};
        }
        return result;
    }

    static inline std::unique_ptr<test::ScratchDir> s_dir;
    static inline fs::path s_scene;
    static inline BlenderCaptureStats s_stats;
    static inline std::string s_failure;
};

TEST(BlenderCamera, LensShiftAndAxesFromTheIntrinsics) {
    Camera c;
    c.name = "c";
    c.width = 64;
    c.height = 48;
    c.fx = c.fy = 40;
    c.cx = 20;
    c.cy = 30;
    c.C = Vec3d(1, 2, 3);
    const BlenderCamera b = blenderCameraOf(c);
    EXPECT_FALSE(b.panorama);
    EXPECT_DOUBLE_EQ(b.lens_mm, 40.0 * 36 / 64);
    EXPECT_DOUBLE_EQ(b.shift_x, (32.0 - 20) / 64);  // the image reaches further right
    EXPECT_DOUBLE_EQ(b.shift_y, (30.0 - 24) / 64);  // ... and further up
    // odibr's camera looks down +z with y down; Blender's down −Z with +Y up.
    EXPECT_EQ(b.matrix_world.col(1).head<3>(), Vec3d(0, -1, 0));
    EXPECT_EQ(b.matrix_world.col(2).head<3>(), Vec3d(0, 0, -1));
    EXPECT_EQ(b.matrix_world.col(3).head<3>(), c.C);

    c.projection = Projection::Equirectangular;
    c.hor_min_deg = -60;
    c.hor_max_deg = 120;
    c.ver_min_deg = -45;
    c.ver_max_deg = 90;
    const BlenderCamera p = blenderCameraOf(c);
    EXPECT_TRUE(p.panorama);
    EXPECT_DOUBLE_EQ(p.longitude_min, -radians(120));  // Blender's longitude grows to the right
    EXPECT_DOUBLE_EQ(p.longitude_max, radians(60));
    EXPECT_DOUBLE_EQ(p.latitude_min, -radians(45));
    EXPECT_DOUBLE_EQ(p.latitude_max, radians(90));
}

TEST(BlenderCamera, RefusesWhatBlenderCannotRender) {
    Camera c;
    c.name = "wide";
    c.width = c.height = 32;
    c.fx = 30;
    c.fy = 31;
    c.cx = c.cy = 16;
    try {
        (void)blenderCameraOf(c);
        FAIL() << "fx != fy accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("square pixels"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("'wide' Focal"), std::string::npos) << e.what();
    }
    c.fy = 30;
    c.distortion.k1 = 0.1;
    EXPECT_THROW((void)blenderCameraOf(c), Error);
}

// (a) Blender's projection of the scene's vertices (perspective), and the world position Cycles
// hit through each pixel (every camera), land where odibr's camera model puts them.
TEST_F(BlenderCapture, OdibrsCameraModelIsCyclesOwn) {
    for (const Camera& camera : conventionCameras()) {
        SCOPED_TRACE(camera.name);
        if (camera.projection == Projection::Perspective) {
            const json j =
                json::parse(test::readText(s_dir->path() / "probe" / (camera.name + ".json")));
            double worst = 0;
            int seen = 0;
            for (std::size_t i = 0; i < j["world"].size(); ++i) {
                const Vec3d world(j["world"][i][0], j["world"][i][1], j["world"][i][2]);
                const auto& view = j["view"][i];
                const Vec2d blender(view[0].get<double>() * camera.width,
                                    (1 - view[1].get<double>()) * camera.height);
                // In the image and in front of the camera: beyond, Blender's single-precision
                // arithmetic loses the hundredth of a pixel.
                if (!(view[2].get<double>() > 0.1) || !camera.contains(blender)) continue;
                const auto odibr = camera.projectCamera(camera.toCamera(world));
                ASSERT_TRUE(odibr);
                worst = std::max(worst, (*odibr - blender).norm());
                ++seen;
            }
            EXPECT_GT(seen, 100);
            EXPECT_LT(worst, 0.01) << "px, over " << seen << " vertices";
        }
        const Passes passes = passesOf(camera);
        ASSERT_EQ(passes.stored.image.width, camera.width);
        ASSERT_EQ(passes.stored.image.height, camera.height);
        double worst_px = 0, worst_z = 0;
        int hits = 0;
        for (int y = 0; y < camera.height; ++y) {
            for (int x = 0; x < camera.width; ++x) {
                const std::size_t p = std::size_t(y) * std::size_t(camera.width) + std::size_t(x);
                if (passes.at(p, "IndexOB.X") <= 0) continue;
                const Vec3d world(passes.at(p, "Position.X"), passes.at(p, "Position.Y"),
                                  passes.at(p, "Position.Z"));
                const Vec3d local = camera.toCamera(world);
                const auto px = camera.projectCamera(local);
                ASSERT_TRUE(px);
                Vec2d offset = *px - Vec2d(x + 0.5, y + 0.5);
                if (camera.hasFullLongitude()) {  // the seam: column 0 and column W meet
                    offset.x() -= camera.width * std::round(offset.x() / camera.width);
                }
                worst_px = std::max(worst_px, offset.norm());
                // The Z pass: planar z for perspective cameras, distance for panoramas.
                const double depth = camera.depthOf(local);
                worst_z = std::max(worst_z, std::abs(passes.at(p, "Depth.Z") - depth) / depth);
                ++hits;
            }
        }
        EXPECT_EQ(hits, camera.width * camera.height) << "the room is closed";
        EXPECT_LT(worst_px, 0.01) << "px between Cycles' hit and the pixel centre";
        EXPECT_LT(worst_z, 1e-5) << "relative, Z pass against odibr's depth of the hit";
    }
}

// (b) The depth maps odibr wrote hold the exact distance of the scene's planes along odibr's
// rays through the pixel centres.
TEST_F(BlenderCapture, DepthMapsHoldTheScenesPlanes) {
    const std::map<int, Plane> scene_planes = planes();
    const CameraList gt = readCameraList(s_dir->path() / "lf" / "gt" / "cameras.json");
    for (const Camera& camera : conventionCameras()) {
        SCOPED_TRACE(camera.name);
        const Passes passes = passesOf(camera);
        const Image depth =
            readImageFile(s_dir->path() / "lf" / "gt" / (camera.name + "_depth.exr")).image;
        const auto index = [&](int x, int y) {
            return int(passes.at(std::size_t(y) * std::size_t(camera.width) + std::size_t(x),
                                 "IndexOB.X"));
        };
        double worst = 0;
        int checked = 0;
        for (int y = 1; y + 1 < camera.height; ++y) {
            for (int x = 1; x + 1 < camera.width; ++x) {
                const auto plane = scene_planes.find(index(x, y));
                if (plane == scene_planes.end()) continue;
                bool interior =
                    true;  // away from the plane's edges, where the centre ray may miss it
                for (int dy = -1; dy <= 1; ++dy) {
                    for (int dx = -1; dx <= 1; ++dx)
                        interior &= index(x + dx, y + dy) == plane->first;
                }
                if (!interior) continue;
                const auto planeDepth = [&](const Vec2d& px) {
                    const Vec3d dir = camera.rayDirection(px);
                    const Plane& pl = plane->second;
                    const double t = pl.normal.dot(pl.point - camera.C) / pl.normal.dot(dir);
                    return camera.depthOf(camera.toCamera(camera.C + t * dir));
                };
                // Exact to the 0.01 px at which Cycles' rays are proven above: the depth change
                // over that distance, and float precision.
                const Vec2d centre(x + 0.5, y + 0.5);
                const double expected = planeDepth(centre);
                double tolerance = 1e-5 * expected;
                for (const Vec2d& step : {Vec2d(0.01, 0), Vec2d(0, 0.01)}) {
                    tolerance += std::max(std::abs(planeDepth(centre + step) - expected),
                                          std::abs(planeDepth(centre - step) - expected));
                }
                const double stored =
                    depth.pixels[std::size_t(y) * std::size_t(camera.width) + std::size_t(x)];
                worst = std::max(worst, std::abs(stored - expected) / tolerance);
                ++checked;
            }
        }
        EXPECT_GT(checked, camera.width * camera.height / 4);
        EXPECT_LE(worst, 1.0) << "of the tolerance, over " << checked << " plane pixels";
        const auto entry =
            std::find_if(gt.cameras.begin(), gt.cameras.end(),
                         [&](const CameraEntry& e) { return e.camera.name == camera.name; });
        ASSERT_NE(entry, gt.cameras.end());
        EXPECT_EQ(entry->depth_is_distance, camera.projection == Projection::Equirectangular);
        EXPECT_FALSE(entry->has_invalid_depth);
    }
}

// (c) odibr's render of the gt cameras from the 42-camera rig against Blender's render of them.
// At kSamples Blender's own noise, seed against seed, is 39.5 dB on the centre views, where odibr
// renders 37.2 dB (the warper 32.9).
TEST_F(BlenderCapture, OdibrsRenderMatchesBlenders) {
    const fs::path lf = s_dir->path() / "lf";
    const fs::path out = s_dir->path() / "render";
    const auto result =
        test::runOdibr("render " + lf.string() + " --views " +
                       (lf / "gt" / "cameras.json").string() + " --out " + out.string());
    ASSERT_EQ(result.exit_code, 0) << result.err;
    const auto eval = test::runOdibr("eval " + out.string() + " " + (lf / "gt").string() +
                                     " --json " + (s_dir->path() / "eval.json").string());
    ASSERT_EQ(eval.exit_code, 0) << eval.err;
    const json figures = json::parse(test::readText(s_dir->path() / "eval.json"));
    // The centre views see what the rig sees at its own resolution; the convention cameras,
    // placed and shaped oddly, only have to be right.
    double centre_sum = 0;
    int centre_views = 0;
    for (const auto& view : figures["views"]) {
        EXPECT_GE(view["psnr_valid"].get<double>(), 30.0) << view.dump();
        if (view["name"].get<std::string>().rfind("A_", 0) == 0) {
            centre_sum += view["psnr_valid"].get<double>();
            ++centre_views;
        }
    }
    ASSERT_EQ(centre_views, 4);
    EXPECT_GE(centre_sum / centre_views, 35.0);
    EXPECT_TRUE(s_stats.complete);
    EXPECT_EQ(s_stats.rendered, 42u + 4u + 4u);
}

}  // namespace
}  // namespace odibr
