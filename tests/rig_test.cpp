// Rig generators: counts, spacing, axes, roll convention and the spec grammar.

#include <gtest/gtest.h>

#include <cmath>

#include "odibr/camera_convert.h"
#include "odibr/camera_json.h"
#include "odibr/error.h"
#include "odibr/lightfield.h"
#include "odibr/rig.h"
#include "test_support.h"

namespace odibr {
namespace {

std::vector<Camera> rig(const std::string& spec) {
    CameraSettings settings;
    settings.width = settings.height = 16;
    return makeRig(parseRigSpec(spec), settings);
}

void expectOrthonormal(const Mat3d& R) {
    EXPECT_LT((R.transpose() * R - Mat3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
}

// Image up is world +Z projected: the camera's x axis is horizontal and its y axis (down)
// never points up.
void expectRollConvention(const Camera& c) {
    expectOrthonormal(c.R_wc);
    EXPECT_NEAR(c.R_wc.col(0).z(), 0.0, 1e-12) << c.name;
    EXPECT_LE(c.R_wc.col(1).z(), 1e-12) << c.name;
}

TEST(Rig, IcosphereCountsFollowBlender) {
    EXPECT_EQ(rig("icosphere:1:0.4").size(), 12u);
    EXPECT_EQ(rig("icosphere:2:0.4").size(), 42u);
    EXPECT_EQ(rig("icosphere:3:0.4").size(), 162u);
    EXPECT_EQ(rig("icosphere:4:0.4").size(), 642u);
}

TEST(Rig, IcosphereSpacingOfTheDevRig) {
    const auto cameras = rig("icosphere:2:0.4");
    EXPECT_NEAR(medianNeighbourSpacing(cameras), 0.219, 0.001);
    EXPECT_NEAR(medianNeighbourSpacing(rig("icosphere:3:0.4")), 0.110, 0.001);
    for (const Camera& c : cameras) EXPECT_NEAR(c.C.norm(), 0.4, 1e-12);
}

TEST(Rig, IcosphereMatchesTheSharedDataset) {
    ODIBR_REQUIRE_SHARED(dir, "classroom_ico42_256");
    const CameraList shared = readCameraList(dir / "cameras.json");
    const auto cameras = rig("icosphere:2:0.4");
    ASSERT_EQ(shared.cameras.size(), cameras.size());
    for (const CameraEntry& e : shared.cameras) {
        const Camera* nearest = &cameras.front();
        for (const Camera& c : cameras) {
            if ((c.C - e.camera.C).norm() < (nearest->C - e.camera.C).norm()) nearest = &c;
        }
        EXPECT_LT((nearest->C - e.camera.C).norm(), 1e-5) << e.camera.name;
        EXPECT_LT((nearest->R_wc - e.camera.R_wc).cwiseAbs().maxCoeff(), 1e-5) << e.camera.name;
    }
}

TEST(Rig, SpheresFaceOutwardOrInward) {
    for (const std::string type : {"icosphere:2:0.5", "uvsphere:6:12:0.5"}) {
        for (const Camera& c : rig(type)) {
            EXPECT_LT((c.axis() - c.C.normalized()).norm(), 1e-12) << type << " " << c.name;
        }
        for (const Camera& c : rig(type + ":in")) {
            EXPECT_LT((c.axis() + c.C.normalized()).norm(), 1e-12) << type << " " << c.name;
        }
    }
}

TEST(Rig, RollConventionAndPoles) {
    for (const Camera& c : rig("uvsphere:6:12:0.5")) expectRollConvention(c);
    for (const Camera& c : rig("icosphere:3:0.5:in")) expectRollConvention(c);
    // Looking up, image up is −X (so down, the y axis, is +X); looking down, up is +X.
    const Mat3d up = rotationLookingAlong(Vec3d::UnitZ());
    const Mat3d down = rotationLookingAlong(-Vec3d::UnitZ());
    EXPECT_LT((up.col(1) - Vec3d::UnitX()).norm(), 1e-12);
    EXPECT_LT((down.col(1) + Vec3d::UnitX()).norm(), 1e-12);
    expectOrthonormal(up);
    expectOrthonormal(down);
}

TEST(Rig, OrientationAgreesWithMpegYawPitch) {
    // MPEG: yaw about +Z from +X, positive pitch looks down, roll 0.
    for (double yaw : {0.0, 30.0, -120.0}) {
        for (double pitch : {0.0, 40.0, -75.0, 90.0, -90.0}) {
            const Mat3d expected = worldFromCameraFromMpeg({yaw, pitch, 0});
            const Mat3d R = rotationLookingAlong(expected.col(2));
            const bool pole = std::abs(pitch) == 90;
            // At the poles only yaw 0 is the convention's choice.
            if (!pole || yaw == 0) {
                EXPECT_LT((R - expected).cwiseAbs().maxCoeff(), 1e-12) << yaw << " " << pitch;
            }
        }
    }
}

TEST(Rig, UvSphereThinsOutTowardsThePoles) {
    const UvSphereRig uv{8, 16, 1.0, Facing::Outward};
    const auto poses = rigPoses(uv);
    // Count per ring, poles included, from north to south.
    std::vector<int> per_ring;
    double last_z = 2;
    for (const RigPose& p : poses) {
        if (std::abs(p.position.z() - last_z) > 1e-9)
            per_ring.push_back(0), last_z = p.position.z();
        ++per_ring.back();
    }
    ASSERT_EQ(per_ring.size(), 9u);
    EXPECT_EQ(per_ring.front(), 1);
    EXPECT_EQ(per_ring.back(), 1);
    EXPECT_EQ(per_ring[4], 16);  // the equator
    for (int i = 1; i <= 4; ++i) {
        EXPECT_LE(per_ring[i - 1], per_ring[i]);
        EXPECT_EQ(per_ring[i], per_ring[8 - i]);  // symmetric about the equator
    }
    for (const RigPose& p : poses) EXPECT_NEAR(p.position.norm(), 1.0, 1e-12);
}

TEST(Rig, PlaneGridAndHexagonalSpacing) {
    for (const std::string spec : {"plane:5:4:0.1", "plane:5:4:0.1:hex"}) {
        const auto cameras = rig(spec);
        ASSERT_EQ(cameras.size(), 20u) << spec;
        EXPECT_NEAR(medianNeighbourSpacing(cameras), 0.1, 1e-12) << spec;
        EXPECT_LT(rigCentre(cameras).norm(), 1e-12) << spec;
        for (const Camera& c : cameras) {
            EXPECT_LT((c.axis() - Vec3d::UnitX()).norm(), 1e-12);
            EXPECT_EQ(c.C.x(), 0.0);
            expectRollConvention(c);
        }
    }
    // Hexagonal rows are √3/2 apart, and every other row is shifted by half a spacing.
    const auto hex = rigPoses(PlaneRig{3, 2, 1.0, PlanePattern::Hexagonal, 0, Facing::Outward});
    EXPECT_NEAR(hex[0].position.z() - hex[3].position.z(), std::sqrt(3.0) / 2, 1e-12);
    EXPECT_NEAR(hex[0].position.y() - hex[3].position.y(), 0.5, 1e-12);
    // The first camera is top left as the cameras see it: image left is world +Y.
    EXPECT_GT(rig("plane:3:3:0.1")[0].C.y(), 0);
    EXPECT_GT(rig("plane:3:3:0.1")[0].C.z(), 0);
}

TEST(Rig, CurvedPlanes) {
    const double R = 2.0;
    for (const Camera& c : rig("plane:5:3:0.2:curve=2")) {  // convex: axes leave (−R, 0, 0)
        const Vec3d from_centre = c.C - Vec3d(-R, 0, 0);
        EXPECT_NEAR(from_centre.norm(), R, 1e-12);
        EXPECT_LT((c.axis() - from_centre / R).norm(), 1e-12);
    }
    for (const Camera& c : rig("plane:5:3:0.2:curve=2:in")) {  // concave: axes meet at (R, 0, 0)
        const Vec3d to_focus = Vec3d(R, 0, 0) - c.C;
        EXPECT_NEAR(to_focus.norm(), R, 1e-12);
        EXPECT_LT((c.axis() - to_focus / R).norm(), 1e-12);
    }
    // The middle camera of an odd grid stays at the origin looking +X.
    const Camera middle = rig("plane:3:3:0.2:curve=1")[4];
    EXPECT_LT(middle.C.norm(), 1e-12);
    EXPECT_THROW((void)rig("plane:20:1:0.5:curve=1"), Error);  // folds past a quarter turn
}

TEST(Rig, SharpCubeFacesOnly) {
    const auto poses = rigPoses(CubeRig{3, 1.0, 0, Facing::Outward});
    ASSERT_EQ(poses.size(), 54u);
    for (const RigPose& p : poses) {
        // On a face, looking along that face's normal.
        Eigen::Index axis;
        p.position.cwiseAbs().maxCoeff(&axis);
        EXPECT_NEAR(std::abs(p.position[axis]), 0.5, 1e-12);
        EXPECT_LT((p.axis - std::copysign(1.0, p.position[axis]) * Vec3d::Unit(axis)).norm(),
                  1e-12);
    }
}

TEST(Rig, RoundedCubeTurnsEdgeAndCornerCameras) {
    const double h = 0.5, r = 0.2;
    const auto poses = rigPoses(CubeRig{3, 1.0, r, Facing::Outward});
    ASSERT_EQ(poses.size(), 6u * 9 + 12 * 3 + 8);
    int diagonal = 0;
    for (const RigPose& p : poses) {
        // On the rounded surface (R from the inner box), looking along its normal.
        const Vec3d q = p.position.cwiseMax(-(h - r)).cwiseMin(h - r);
        EXPECT_NEAR((p.position - q).norm(), r, 1e-12);
        EXPECT_LT((p.axis - (p.position - q) / r).norm(), 1e-12);
        if (std::abs(std::abs(p.axis.x()) - 1 / std::sqrt(3.0)) < 1e-12 &&
            std::abs(std::abs(p.axis.z()) - 1 / std::sqrt(3.0)) < 1e-12) {
            ++diagonal;
        }
    }
    EXPECT_EQ(diagonal, 8);  // the corner cameras
    for (const RigPose& p : rigPoses(CubeRig{3, 1.0, r, Facing::Inward})) {
        EXPECT_LT(p.axis.dot(p.position), 0);
    }
}

TEST(Rig, CameraModel) {
    CameraSettings s;
    s.width = 256;
    s.height = 128;
    s.fov_deg = 90;
    const Camera c = makeCamera(s, "c", Vec3d(1, 2, 3), Mat3d::Identity());
    EXPECT_DOUBLE_EQ(c.fx, 128);
    EXPECT_DOUBLE_EQ(c.fy, 128);
    EXPECT_DOUBLE_EQ(c.cx, 128);
    EXPECT_DOUBLE_EQ(c.cy, 64);
    EXPECT_EQ(c.C, Vec3d(1, 2, 3));
    s.fov_deg = 180;
    EXPECT_THROW((void)makeCamera(s, "c", Vec3d::Zero(), Mat3d::Identity()), Error);
    s.fov_deg = 90;
    s.depth_near = 5, s.depth_far = 1;
    EXPECT_THROW((void)makeCamera(s, "c", Vec3d::Zero(), Mat3d::Identity()), Error);

    const Resolution erp = parseResolution("512", Projection::Equirectangular);
    EXPECT_EQ(erp.width, 512);
    EXPECT_EQ(erp.height, 256);
    const Resolution wh = parseResolution("640x480", Projection::Perspective);
    EXPECT_EQ(wh.width, 640);
    EXPECT_EQ(wh.height, 480);
    for (const char* bad : {"0", "12x", "x4", "axb", "-3", "99999999"}) {
        EXPECT_THROW((void)parseResolution(bad, Projection::Perspective), Error) << bad;
    }
    EXPECT_EQ(parseProjection("erp"), Projection::Equirectangular);
    EXPECT_THROW((void)parseProjection("fisheye"), Error);
}

TEST(Rig, NamesAreZeroPaddedAndCentred) {
    CameraSettings s;
    const auto cameras = makeRig(parseRigSpec("icosphere:1:1"), s, Vec3d(10, 0, 0), "cam");
    EXPECT_EQ(cameras.front().name, "cam000");
    EXPECT_EQ(cameras.back().name, "cam011");
    EXPECT_LT((rigCentre(cameras) - Vec3d(10, 0, 0)).norm(), 1e-12);
    EXPECT_EQ(rig("icosphere:5:1").back().name, "v2561");
}

TEST(RigSpec, CanonicalTextRoundTrips) {
    for (const std::string spec :
         {"icosphere:2:0.4", "icosphere:3:1.5:in", "uvsphere:8:16:0.5", "uvsphere:4:9:2:in",
          "plane:5:3:0.1", "plane:5:3:0.1:hex:curve=2:in", "cube:3:1", "cube:2:1.5:round=0.25"}) {
        EXPECT_EQ(rigSpecText(parseRigSpec(spec)), spec);
    }
    EXPECT_EQ(rigSpecText(parseRigSpec("plane:2:2:0.5:in:grid:out:curve=0")), "plane:2:2:0.5");
}

TEST(RigSpec, BadSpecsNameFieldValueAndPart) {
    const std::pair<std::string, std::string> bad[] = {
        {"", "unknown rig type"},
        {"sphere:2:0.4", "unknown rig type 'sphere'"},
        {"icosphere", "too few values"},
        {"icosphere:2", "too few values"},
        {"icosphere:x:0.4", "SUBDIV 'x'"},
        {"icosphere:0:0.4", "SUBDIV 0"},
        {"icosphere:10:0.4", "SUBDIV 10"},
        {"icosphere:2.5:0.4", "SUBDIV '2.5'"},
        {"icosphere:2:-1", "RADIUS -1"},
        {"icosphere:2:0", "RADIUS 0"},
        {"icosphere:2:nan", "RADIUS 'nan'"},
        {"icosphere:2:0.4m", "RADIUS '0.4m'"},
        {"icosphere:2:0.4:sideways", "unknown option 'sideways'"},
        {"icosphere:2:0.4:", "unknown option ''"},
        {"icosphere:2:0.4:hex", "unknown option 'hex'"},
        {"uvsphere:1:8:1", "RINGS 1"},
        {"uvsphere:4:2:1", "SEGMENTS 2"},
        {"uvsphere:100000:100000:1", "cameras is more than"},
        {"plane:3:3:0.1:round=0.1", "unknown option 'round=0.1'"},
        {"plane:3:3:0.1:curve=-1", "curve -1"},
        {"plane:0:3:0.1", "NX 0"},
        {"cube:3:1:round=0.6", "round must be at most SIZE/2"},
        {"cube:3:1:curve=2", "unknown option 'curve=2'"},
    };
    for (const auto& [spec, part] : bad) {
        try {
            (void)parseRigSpec(spec, "--rig");
            ADD_FAILURE() << "accepted " << spec;
        } catch (const Error& e) {
            EXPECT_EQ(e.field(), "--rig") << spec;
            EXPECT_EQ(e.value(), spec);
            EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
        }
    }
}

TEST(RigCli, WritesMpegCameras) {
    const test::ScratchDir dir("rig-cli");
    const auto ok = test::runOdibr(
        "rig icosphere 2 0.4 --res 64 --fov 110 --depth-range 0.5,10 "
        "--out " +
        (dir / "cameras.json").string());
    ASSERT_EQ(ok.exit_code, 0) << ok.err;
    EXPECT_NE(ok.out.find("42 cameras"), std::string::npos) << ok.out;
    const CameraList list = readCameraList(dir / "cameras.json");
    ASSERT_EQ(list.cameras.size(), 42u);
    const Camera& c = list.cameras.front().camera;
    EXPECT_EQ(c.name, "v000");
    EXPECT_EQ(c.width, 64);
    EXPECT_NEAR(c.fx, 32 / std::tan(radians(55)), 1e-9);
    EXPECT_DOUBLE_EQ(c.depth_near, 0.5);
    EXPECT_DOUBLE_EQ(c.depth_far, 10);

    const auto bad = test::runOdibr("rig cube:3:1:round=0.9 --out " + (dir / "x.json").string());
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.err.find("cube:3:1:round=0.9"), std::string::npos) << bad.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "x.json"));
}

}  // namespace
}  // namespace odibr
