// The MPEG camera JSON (io/camera_json): what is written reads back exactly, for perspective
// and equirectangular cameras, 10 km from the origin too, and every bad field is named with its
// file, camera, key and value.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "hard_case_support.h"
#include "odibr/camera_convert.h"
#include "odibr/camera_json.h"
#include "odibr/error.h"

namespace odibr {
namespace {

using nlohmann::json;
using namespace test;

CameraEntry perspectiveEntry() {
    CameraEntry e;
    e.camera =
        makeCamera(cameraSettings(640, 360, 72.5), "cam_7", {1.2345678901234, -0.1 / 3, 2e-7},
                   worldFromCameraFromMpeg({-33.3, 12.1, 175.2}));
    e.camera.fx = 501.123456789, e.camera.fy = 499.876543211;
    e.camera.cx = 320.3, e.camera.cy = 179.7;
    e.camera.distortion = {-0.21, 0.05, 0.001, -0.0015, -0.004};
    e.camera.depth_near = 0.3, e.camera.depth_far = 123.456;
    e.color_file = "colour/cam_7.png", e.depth_file = "depth/cam_7.exr";
    e.bit_depth_color = 10, e.bit_depth_depth = 12;
    e.has_invalid_depth = true;
    e.depth_quantization = DepthQuantization::Linear;
    e.depth_is_distance = true;
    return e;
}

CameraEntry equirectangularEntry() {
    CameraEntry e;
    CameraSettings s;
    s.projection = Projection::Equirectangular;
    s.width = 512, s.height = 200;
    e.camera = makeCamera(s, "erp", {-4, 5.5, 0.125}, worldFromCameraFromMpeg({90, -90, 180}));
    e.camera.hor_min_deg = -150, e.camera.hor_max_deg = 170.5;
    e.camera.ver_min_deg = -60.25, e.camera.ver_max_deg = 80;
    e.camera.depth_near = 0.1, e.camera.depth_far = 1000;
    e.depth_is_distance = true;
    return e;
}

// Every field of an entry but the rotation, in one comparable value.
auto fieldsOf(const CameraEntry& e) {
    const Camera& c = e.camera;
    const Distortion& d = c.distortion;
    return std::make_tuple(
        c.name, int(c.projection), c.width, c.height, c.fx, c.fy, c.cx, c.cy, d.k1, d.k2, d.p1,
        d.p2, d.k3, c.hor_min_deg, c.hor_max_deg, c.ver_min_deg, c.ver_max_deg, c.C.x(), c.C.y(),
        c.C.z(), c.depth_near, c.depth_far, e.color_file, e.depth_file, e.bit_depth_color,
        e.bit_depth_depth, e.has_invalid_depth, int(e.depth_quantization), e.depth_is_distance);
}

// Every field read back equals the one written; the rotation is written as MPEG angles
// (mpegAnglesOf) and reads back as exactly the matrix of those angles, within 1e-15 of the
// original.
void expectReadsBack(const CameraEntry& written, const CameraEntry& read) {
    EXPECT_EQ(fieldsOf(read), fieldsOf(written));
    const Mat3d& R = written.camera.R_wc;
    EXPECT_EQ(read.camera.R_wc, worldFromCameraFromMpeg(mpegAnglesOf(R)));
    EXPECT_LE((read.camera.R_wc - R).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(CameraJson, PerspectiveAndEquirectangularRoundTripExactly) {
    CameraList list;
    list.content_name = "round trip";
    list.cameras = {perspectiveEntry(), equirectangularEntry()};
    const std::string text = cameraListText(list);
    const CameraList back = parseCameraList(text, "list.json");
    EXPECT_EQ(back.content_name, list.content_name);
    ASSERT_EQ(back.cameras.size(), 2u);
    expectReadsBack(list.cameras[0], back.cameras[0]);
    expectReadsBack(list.cameras[1], back.cameras[1]);
    // Only the keys of each projection are written.
    const json root = json::parse(text);
    EXPECT_TRUE(root["cameras"][0].contains("Focal"));
    EXPECT_FALSE(root["cameras"][0].contains("Hor_range"));
    EXPECT_EQ(root["cameras"][0]["DepthType"], "Distance");
    EXPECT_FALSE(root["cameras"][1].contains("Focal"));
    EXPECT_FALSE(root["cameras"][1].contains("DepthType"));
    EXPECT_FALSE(root["cameras"][1].contains("NameColor"));
    // Through a file, the same text.
    const ScratchDir dir("camera-json");
    writeCameraList(dir / "cameras.json", list);
    EXPECT_EQ(readText(dir / "cameras.json"), text);
    expectReadsBack(list.cameras[0], readCameraList(dir / "cameras.json").cameras[0]);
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

// A valid camera "a" whose one field a case replaces (or removes, with a null value).
struct FieldCase {
    const char* key;
    json value;
    bool equirectangular;
    std::string field, shown, reason;
};

TEST(CameraJson, FieldErrorsNameTheFileCameraKeyAndValue) {
    const std::vector<FieldCase> cases = {
        {"Position", nullptr, false, "camera 'a' Position", "", "missing key"},
        {"Position", {0, "x", 0}, false, "camera 'a' Position", "[0,\"x\",0]", "expected a number"},
        {"Rotation",
         {0, 0},
         false,
         "camera 'a' Rotation",
         "[0,0]",
         "expected an array of 3 numbers"},
        {"Focal", {8, 0}, false, "camera 'a' Focal", "[8,0]", "expected positive focal lengths"},
        {"Projection", "Fisheye", false, "camera 'a' Projection", "\"Fisheye\"",
         "expected Perspective or Equirectangular"},
        {"Depth_range",
         {10, 0.5},
         false,
         "camera 'a' Depth_range",
         "[10,0.5]",
         "expected 0 < near < far"},
        {"Resolution",
         {8.5, 8},
         false,
         "camera 'a' Resolution",
         "[8.5,8]",
         "expected two integers in [1, 65536]"},
        {"BitDepthColor", 17, false, "camera 'a' BitDepthColor", "17", "out of range [1, 16]"},
        {"NameDepth", "../d.exr", false, "camera 'a' NameDepth", "\"../d.exr\"",
         "file name leaves the dataset folder"},
        {"DepthQuantization", "Log", false, "camera 'a' DepthQuantization", "\"Log\"",
         "expected Inverse or Linear"},
        {"Name", "a/b", false, "cameras[0] Name", "\"a/b\"",
         "expected a non-empty name without '/', '\\' or control characters"},
        {"Hor_range",
         {-180, 200},
         true,
         "camera 'a' Hor_range",
         "[-180,200]",
         "expected min < max spanning at most 360 degrees"},
        {"Ver_range",
         {-95, 90},
         true,
         "camera 'a' Ver_range",
         "[-95,90]",
         "expected -90 <= min < max <= 90"},
        {"DepthType", "Planar", true, "camera 'a' DepthType", "\"Planar\"",
         "equirectangular depth is always a distance"},
    };
    for (const FieldCase& c : cases) {
        CameraList list;
        list.cameras = {c.equirectangular ? equirectangularEntry() : perspectiveEntry()};
        list.cameras[0].camera.name = "a";
        json root = json::parse(cameraListText(list));
        if (c.value.is_null()) {
            root["cameras"][0].erase(c.key);
        } else {
            root["cameras"][0][c.key] = c.value;
        }
        try {
            (void)parseCameraList(root.dump(), "lf/cameras.json");
            ADD_FAILURE() << c.key << " = " << c.value << " was accepted";
        } catch (const Error& e) {
            EXPECT_EQ(e.file(), "lf/cameras.json") << c.key;
            EXPECT_EQ(e.field(), c.field) << c.key;
            EXPECT_EQ(e.value(), c.shown) << c.key;
            EXPECT_EQ(e.reason(), c.reason) << c.key;
        }
    }
}

// Errors of the document itself: the message is the one line the command line prints.
TEST(CameraJson, DocumentErrorsAreOneLine) {
    CameraList twice;
    twice.cameras = {perspectiveEntry(), perspectiveEntry()};
    const std::vector<std::pair<std::string, std::string>> cases = {
        {cameraListText(twice), "x.json: cameras[1] Name = \"cam_7\": duplicate camera name"},
        {R"({"cameras": []})", "x.json: cameras = []: no cameras"},
        {R"({"cameras": {"a": 1}})", "x.json: cameras = {\"a\":1}: expected an array"},
        {R"([1])", "x.json: expected a JSON object at the top level"},
        {R"({"cameras": [{"Name": "a", "Name": "b"}]})", "x.json: cameras[0].Name: duplicate key"},
        {R"({"cameras": [{"Position": [0, 1e999, 0]}]})",
         "x.json: cameras[0].Position[1] = 1e999: number out of range"},
    };
    for (const auto& [text, message] : cases) {
        try {
            (void)parseCameraList(text, "x.json");
            ADD_FAILURE() << text << " was accepted";
        } catch (const Error& e) {
            EXPECT_EQ(std::string(e.what()), message);
        }
    }
    try {
        (void)readCameraList("/nonexistent/cameras.json");
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), "/nonexistent/cameras.json: file not found");
    }
}

// Lens distortion the model cannot invert over the image (the distorted radius turns back inside
// it, so a pixel has two undistorted directions or none) is refused with the camera and field
// named; distortion that stays monotonic loads, and every pixel's ray projects back onto it.
TEST(CameraJson, DistortionThatFoldsInsideTheImageIsRefused) {
    const auto withDistortion = [](double k1, double fov_deg) {
        CameraEntry e;
        e.camera = makeCamera(cameraSettings(64, 64, fov_deg), "wide", Vec3d::Zero(),
                              worldFromCameraFromMpeg({}));
        e.camera.distortion.k1 = k1;
        e.camera.depth_near = 0.5, e.camera.depth_far = 10;
        e.color_file = "wide.png", e.depth_file = "wide.exr";
        CameraList list;
        list.cameras = {e};
        return cameraListText(list);
    };
    try {
        (void)parseCameraList(withDistortion(-0.5, 120), "cams.json");
        FAIL() << "a folding distortion was accepted";
    } catch (const Error& e) {
        EXPECT_EQ(e.field(), "camera 'wide' Distortion") << e.what();
        EXPECT_EQ(e.file(), "cams.json") << e.what();
    }
    const CameraList mild = parseCameraList(withDistortion(-0.1, 60), "cams.json");
    const Camera& cam = mild.cameras.front().camera;
    for (int y = 0; y < 64; ++y) {
        for (int x = 0; x < 64; ++x) {
            const Vec2d px(x + 0.5, y + 0.5);
            const auto back = cam.projectCamera(cam.directionCamera(px));
            ASSERT_TRUE(back.has_value());
            ASSERT_NEAR((*back - px).norm(), 0.0, 1e-9) << x << "," << y;
        }
    }
}

}  // namespace
}  // namespace odibr
