// The extension job: its output reads back as a light field; a killed run resumes to the same
// bytes; shards and MPI ranks together equal one process; bad input changes nothing.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "odibr/coverage.h"
#include "odibr/error.h"
#include "odibr/extend.h"
#include "odibr/kd_tree.h"
#include "odibr/lightfield.h"
#include "odibr/rig.h"
#include "test_support.h"

namespace odibr {
namespace {

namespace fs = std::filesystem;

const std::string kInput = std::string(ODIBR_SOURCE_DIR) + "/data/classroom_front";
// 54 tiny 360° views through a 20 cm cube in front of the sample rig.
const std::string kJob =
    "--volume box:0.2,0.2,0.2 --max-dist 0.05 --res 64x32 --radius 0.2 --quiet";

std::string extendArgs(const fs::path& out, const std::string& extra = "") {
    return "extend " + kInput + " " + kJob + " --out " + out.string() + " " + extra;
}

// Every file of a folder and its bytes, the progress files left out when asked.
std::map<std::string, std::string> filesOf(const fs::path& dir, bool with_progress = true) {
    return test::filesIn(dir, [&](const std::string& name) {
        return !with_progress && name.rfind("extend-done", 0) == 0;
    });
}

std::size_t doneCount(const fs::path& manifest) {
    try {
        return nlohmann::json::parse(test::readText(manifest)).at("done").size();
    } catch (const std::exception&) {
        return 0;  // not written yet
    }
}

class Extend : public ::testing::Test {
  protected:
    // One uninterrupted run that every other run is compared with.
    static const fs::path& reference() {
        return test::outputOnce("extend-reference",
                                [](const fs::path& out) { return extendArgs(out); });
    }
};

TEST_F(Extend, WritesALightFieldOdibrReadsBack) {
    const LightField lf = loadLightField(reference());
    ASSERT_EQ(lf.views.size(), 54u);
    EXPECT_EQ(lf.views[0].camera().name, "e0000");
    EXPECT_EQ(lf.views[0].camera().projection, Projection::Equirectangular);
    EXPECT_EQ(lf.views[0].color.width, 64);
    std::size_t valid = 0;
    for (const View& v : lf.views) valid += v.depth.pixelCount() - v.invalid_depth;
    EXPECT_GT(valid, 0u);
    const auto r = test::runOdibr("extend --merge --out " + reference().string());
    EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST_F(Extend, KilledRunResumesToTheSameFiles) {
    const test::ScratchDir dir("extend-killed");
    // Kill it hard once a few views are recorded.
    const fs::path manifest = dir / "extend-done.json";
    const bool killed = test::killOdibrWhen(
        {"extend", kInput, "--volume", "box:0.2,0.2,0.2", "--max-dist", "0.05", "--res", "64x32",
         "--radius", "0.2", "--quiet", "--out", dir.path().string()},
        [&] { return doneCount(manifest) >= 5; });
    ASSERT_TRUE(killed) << "the run ended before it could be killed";
    const std::size_t done = doneCount(manifest);
    EXPECT_GE(done, 5u);
    EXPECT_LT(done, 54u);
    EXPECT_FALSE(fs::exists(dir / "cameras.json"));

    const auto rerun = test::runOdibr(extendArgs(dir.path()));
    ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
    test::expectSameFiles(filesOf(reference()), filesOf(dir.path()));
}

TEST_F(Extend, RerunSkipsFinishedViews) {
    const test::ScratchDir dir("extend-rerun");
    fs::copy(reference(), dir.path(),
             fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    // A view whose files went missing is rendered again.
    fs::remove(dir / "e0007_depth.exr");
    const auto r = test::runOdibr(extendArgs(dir.path()));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("53 already done, 1 rendered"), std::string::npos) << r.out;
    test::expectSameFiles(filesOf(reference()), filesOf(dir.path()));
}

TEST_F(Extend, ShardsTogetherEqualTheWholeJob) {
    const test::ScratchDir dir("extend-shards");
    for (const char* shard : {"1/3", "2/3"}) {
        const auto r = test::runOdibr(extendArgs(dir.path(), std::string("--shard ") + shard));
        ASSERT_EQ(r.exit_code, 0) << r.err;
        EXPECT_NE(r.out.find("18 in this share"), std::string::npos) << r.out;
    }
    EXPECT_FALSE(fs::exists(dir / "cameras.json"));
    const auto early = test::runOdibr("extend --merge --out " + dir.path().string());
    EXPECT_EQ(early.exit_code, 2);
    EXPECT_NE(early.err.find("18 of 54 views are not finished"), std::string::npos) << early.err;

    // The last shard writes cameras.json; a merge afterwards rewrites the same file.
    ::setenv("SLURM_ARRAY_TASK_ID", "3", 1);
    ::setenv("SLURM_ARRAY_TASK_COUNT", "3", 1);
    ::setenv("SLURM_ARRAY_TASK_MIN", "1", 1);
    const auto last = test::runOdibr(extendArgs(dir.path(), "--shard auto"));
    ::unsetenv("SLURM_ARRAY_TASK_ID");
    ::unsetenv("SLURM_ARRAY_TASK_COUNT");
    ::unsetenv("SLURM_ARRAY_TASK_MIN");
    ASSERT_EQ(last.exit_code, 0) << last.err;
    EXPECT_NE(last.out.find("complete"), std::string::npos) << last.out;
    const auto merge = test::runOdibr("extend --merge --out " + dir.path().string());
    EXPECT_EQ(merge.exit_code, 0) << merge.err;
    EXPECT_TRUE(fs::exists(dir / "extend-done-shard-3-of-3.json"));
    test::expectSameFiles(filesOf(reference(), false), filesOf(dir.path(), false));
}

TEST_F(Extend, MpiRanksEqualOneProcess) {
    if (std::system("command -v mpirun >/dev/null 2>&1") != 0) GTEST_SKIP() << "no mpirun";
    if (!mpiAvailable()) GTEST_SKIP() << "built without MPI";
    const test::ScratchDir dir("extend-mpi"), log("extend-mpi-log");
    // Open MPI refuses to start as root unless told that is intended (containers, CI).
    const std::string mpirun =
        "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun -n 2 --oversubscribe ";
    const std::string command = mpirun + ODIBR_BINARY + " " + extendArgs(dir.path()) + " >" +
                                (log / "out.txt").string() + " 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << test::readText(log / "out.txt");
    EXPECT_NE(test::readText(log / "out.txt").find("views per MPI rank"), std::string::npos);
    test::expectSameFiles(filesOf(reference()), filesOf(dir.path()));
}

TEST_F(Extend, RefusesAFolderOfAnotherJob) {
    const test::ScratchDir dir("extend-other");
    fs::copy(reference(), dir.path(),
             fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    const auto before = filesOf(dir.path());
    const auto r = test::runOdibr("extend " + kInput +
                                  " --volume box:0.2,0.2,0.2 --max-dist 0.06 --res 64x32 --radius "
                                  "0.2 --quiet --out " +
                                  dir.path().string());
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("covering.max_dist"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    test::expectSameFiles(before, filesOf(dir.path()));
}

TEST_F(Extend, PlayerRendersFromTheKNearestCameras) {
    const test::ScratchDir dir("play");
    const CameraList list = readCameraList(reference() / "cameras.json");
    const Vec3d centre = rigCentre([&] {
        std::vector<Camera> c;
        for (const CameraEntry& e : list.cameras) c.push_back(e.camera);
        return c;
    }());
    std::string trace = "X,Y,Z,Yaw,Pitch,Roll\n";
    std::vector<Vec3d> poses;
    for (int i = 0; i < 6; ++i) {
        poses.push_back(centre + Vec3d(0.03 * std::sin(i), 0.02 * i - 0.05, 0.01 * i));
        trace += std::to_string(poses.back().x()) + "," + std::to_string(poses.back().y()) + "," +
                 std::to_string(poses.back().z()) + "," + std::to_string(30 * i - 60) + ",5,0\n";
    }
    test::writeText(dir / "trace.csv", trace);
    const auto r =
        test::runOdibr("play " + reference().string() + " --poses " + (dir / "trace.csv").string() +
                       " --k 3 --res 32 --out " + (dir / "frames").string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("s per frame"), std::string::npos) << r.out;
    for (int i = 0; i < 6; ++i) {
        EXPECT_TRUE(fs::exists(dir / "frames" / ("frame0000" + std::to_string(i) + ".png")));
    }
    // Each frame names the three extension cameras nearest to its pose.
    std::vector<Vec3d> centres;
    for (const CameraEntry& e : list.cameras) centres.push_back(e.camera.C);
    const KdTree tree(centres);
    std::istringstream csv(test::readText(dir / "frames" / "frames.csv"));
    std::string line;
    std::getline(csv, line);
    for (int i = 0; i < 6 && std::getline(csv, line); ++i) {
        std::set<std::string> expected;
        for (const auto& n : tree.nearest(poses[i], 3))
            expected.insert(list.cameras[n.index].camera.name);
        std::stringstream fields(line);
        std::string field;
        for (int f = 0; f < 5; ++f) std::getline(fields, field, ',');
        std::set<std::string> used;
        std::stringstream names(field);
        for (std::string n; names >> n;) used.insert(n);
        EXPECT_EQ(used, expected) << line;
    }
}

TEST(Coverage, GrowsWithTheRadiusAndFullAtTheCentreOfAWideRig) {
    CameraSettings settings;
    settings.width = settings.height = 64;
    settings.fov_deg = 120;
    const std::vector<Camera> rig = makeRig(parseRigSpec("icosphere:2:0.4"), settings);
    const Volume ball = parseVolume("sphere:0.2");
    double previous = -1;
    for (const double radius : {0.05, 0.15, 0.3, 0.6}) {
        const CoverageProbe probe(rig, {Falloff::Gaussian, radius}, 512);
        EXPECT_DOUBLE_EQ(probe.seenFraction(), 1.0);
        const CoverageReport report = measureCoverage(probe, ball, Vec3d::Zero(), 200);
        EXPECT_GE(report.mean, previous);
        EXPECT_LE(report.min, report.mean);
        previous = report.mean;
        if (radius >= 0.3) {
            EXPECT_DOUBLE_EQ(probe.coveredFraction(Vec3d::Zero()), 1.0);
            EXPECT_GT(report.sphere_radius, 0.0);
            EXPECT_GT(report.cube_half_edge, 0.0);
            EXPECT_LE(report.cube_half_edge, report.sphere_radius + report.step);
        }
    }
    EXPECT_LT(CoverageProbe(rig, {Falloff::Gaussian, 0.05}, 512).coveredFraction(Vec3d::Zero()),
              1.0);
    // A ball smaller than what the rig covers: the search stops at its farthest corner, and the
    // sizes say they are lower bounds; a ball larger is bounded within it.
    const CoverageProbe wide(rig, {Falloff::Gaussian, 0.6}, 512);
    const CoverageReport small =
        measureCoverage(wide, parseVolume("sphere:0.02"), Vec3d::Zero(), 50);
    EXPECT_TRUE(small.sphere_at_limit && small.cube_at_limit);
    EXPECT_NEAR(small.sphere_radius, 0.02 * std::sqrt(3.0), 1e-9);
    const CoverageReport large = measureCoverage(wide, parseVolume("sphere:2"), Vec3d::Zero(), 50);
    EXPECT_FALSE(large.sphere_at_limit);
    EXPECT_LT(large.sphere_radius, 2 * std::sqrt(3.0));
}

TEST(Coverage, CliWritesOneCsvLinePerPosition) {
    const test::ScratchDir dir("coverage");
    const auto r = test::runOdibr(
        "coverage icosphere:2:0.4 --fov 120 --volume box:0.3,0.3,0.2 "
        "--samples 50 --directions 256 --radius 0.3 --csv " +
        (dir / "coverage.csv").string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("full coverage around the rig centre: sphere of radius"),
              std::string::npos)
        << r.out;
    const std::string csv = test::readText(dir / "coverage.csv");
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 51);
    EXPECT_EQ(csv.rfind("x,y,z,covered\n", 0), 0u);
    const auto light_field =
        test::runOdibr("coverage " + kInput + " --volume sphere:0.1 --samples 20");
    EXPECT_EQ(light_field.exit_code, 0) << light_field.err;
    const auto bad = test::runOdibr("coverage notarig:1 --volume sphere:0.1");
    EXPECT_EQ(bad.exit_code, 2);
}

TEST(ExtendCli, CubemapFacesAreSixNamedPerspectiveCameras) {
    const test::ScratchDir dir("extend-cubemap");
    const auto r =
        test::runOdibr("extend " + kInput +
                       " --volume sphere:0.05 --max-dist 0.1 --projection cubemap --res 16 "
                       "--radius 0.2 --quiet --out " +
                       dir.path().string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const LightField lf = loadLightField(dir.path());
    ASSERT_EQ(lf.views.size() % 6, 0u);
    const char* suffixes[6] = {"_px", "_nx", "_py", "_ny", "_pz", "_nz"};
    const Vec3d axes[6] = {Vec3d::UnitX(),  -Vec3d::UnitX(), Vec3d::UnitY(),
                           -Vec3d::UnitY(), Vec3d::UnitZ(),  -Vec3d::UnitZ()};
    for (int f = 0; f < 6; ++f) {
        const Camera& c = lf.views[f].camera();
        EXPECT_EQ(c.name, std::string("e0000") + suffixes[f]);
        EXPECT_EQ(c.projection, Projection::Perspective);
        EXPECT_NEAR(c.fx, 8.0, 1e-9);
        EXPECT_LT((c.axis() - axes[f]).norm(), 1e-12) << c.name;
        EXPECT_EQ(c.C, lf.views[0].camera().C);
    }
}

TEST(ExtendCli, BadInputWritesNothing) {
    const test::ScratchDir dir("extend-bad");
    const fs::path out = dir / "out";
    for (const std::string& args :
         {"extend " + kInput + " --volume box:1,1 --max-dist 0.1 --out " + out.string(),
          "extend " + dir.path().string() + "/nothing --volume box:1,1,1 --max-dist 0.1 --out " +
              out.string(),
          "extend " + kInput + " --volume box:1,1,1 --max-dist 0.1 --shard 4/3 --out " +
              out.string(),
          "extend " + kInput + " --volume box:1,1,1 --max-dist 0.1 --shard auto --out " +
              out.string(),
          "extend " + kInput +
              " --volume box:1,1,1 --max-dist 0.1 --res 64x32 --projection cubemap --out " +
              out.string(),
          "extend " + kInput + " --max-dist 0.1 --out " + out.string(),
          "extend --merge --out " + out.string()}) {
        const auto r = test::runOdibr(args);
        EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_FALSE(fs::exists(out)) << args;
    }
}

TEST(Shard, SplitsIntoContiguousChunks) {
    std::size_t next = 0;
    for (int i = 1; i <= 7; ++i) {
        const ShardRange r = shardRange(parseShard(std::to_string(i) + "/7"), 100);
        EXPECT_EQ(r.first, next);
        EXPECT_GE(r.last - r.first, 14u);
        EXPECT_LE(r.last - r.first, 15u);
        next = r.last;
    }
    EXPECT_EQ(next, 100u);
    EXPECT_TRUE(parseShard("").whole());
    ::setenv("SLURM_ARRAY_TASK_ID", "4", 1);
    ::setenv("SLURM_ARRAY_TASK_COUNT", "5", 1);
    const Shard s = parseShard("auto");
    EXPECT_EQ(s.index, 5);
    EXPECT_EQ(s.count, 5);
    ::setenv("SLURM_ARRAY_TASK_ID", "5", 1);
    EXPECT_THROW((void)parseShard("auto"), Error);
    ::unsetenv("SLURM_ARRAY_TASK_ID");
    ::unsetenv("SLURM_ARRAY_TASK_COUNT");
    for (const char* bad : {"0/3", "4/3", "1/0", "a/b", "1", "1/3/4"}) {
        EXPECT_THROW((void)parseShard(bad), Error) << bad;
    }
}

}  // namespace
}  // namespace odibr
