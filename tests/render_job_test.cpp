// A render in parts (--shard, --tiles, mpirun) merges into the bytes one process writes, for
// stills and for video with moving views and YUV output; a killed part resumes; bad input
// changes nothing.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "odibr/error.h"
#include "odibr/render_job.h"
#include "odibr/shard.h"
#include "test_support.h"

namespace odibr {
namespace {

namespace fs = std::filesystem;

const std::string kInput = std::string(ODIBR_SOURCE_DIR) + "/data/classroom_front";
const std::string kViews = kInput + "/gt/cameras.json";

std::string renderArgs(const fs::path& out, const std::string& extra = "") {
    return "render " + kInput + " --views " + kViews + " --out " + out.string() + " " + extra;
}

// The output files of a render; the report (timings) and the job file differ by design.
std::map<std::string, std::string> outputOf(const fs::path& dir) {
    return test::filesIn(dir, [](const std::string& name) {
        return name == "report.json" || name == "render-job.json";
    });
}

std::size_t partsIn(const fs::path& dir) {
    std::size_t n = 0;
    std::error_code ignored;
    for (const auto& item : fs::directory_iterator(dir / "parts", ignored)) {
        n += item.path().extension() == ".exr" && item.path().filename().string()[0] != '.';
    }
    return n;
}

class RenderJobTest : public ::testing::Test {
  protected:
    // One render by one process that every run in parts is compared with.
    static const fs::path& reference() {
        return test::outputOnce("render-reference",
                                [](const fs::path& out) { return renderArgs(out); });
    }
};

TEST_F(RenderJobTest, ShardsMergedEqualOneProcess) {
    const test::ScratchDir dir("render-shards");
    for (int i = 1; i <= 3; ++i) {
        const auto r =
            test::runOdibr(renderArgs(dir.path(), "--shard " + std::to_string(i) + "/3"));
        ASSERT_EQ(r.exit_code, 0) << r.err;
        EXPECT_NE(r.out.find("this share is done"), std::string::npos) << r.out;
        EXPECT_FALSE(fs::exists(dir / "cameras.json")) << "a shard merged";
    }
    const auto merge = test::runOdibr("render --merge --out " + dir.path().string());
    ASSERT_EQ(merge.exit_code, 0) << merge.err;
    EXPECT_FALSE(fs::exists(dir / "parts"));
    test::expectSameFiles(outputOf(reference()), outputOf(dir.path()));
    // Its report names the radius the shards chose, as one process's does, and every view's
    // seconds.
    const auto merged = nlohmann::json::parse(test::readText(dir / "report.json"));
    const auto single = nlohmann::json::parse(test::readText(reference() / "report.json"));
    EXPECT_TRUE(merged["radius_auto"].get<bool>());
    EXPECT_GT(merged["render"]["radius"].get<double>(), 0);
    EXPECT_DOUBLE_EQ(merged["render"]["radius"].get<double>(), single["radius"].get<double>());
    ASSERT_EQ(merged["views"].size(), single["views"].size());
    for (const auto& view : merged["views"]) EXPECT_GT(view["seconds"].get<double>(), 0) << view;
    // The merged job is done: a rerun of a shard renders nothing and changes nothing.
    const auto again = test::runOdibr(renderArgs(dir.path(), "--shard 2/3"));
    ASSERT_EQ(again.exit_code, 0) << again.err;
    EXPECT_NE(again.out.find("0 rendered"), std::string::npos) << again.out;
    test::expectSameFiles(outputOf(reference()), outputOf(dir.path()));
}

TEST_F(RenderJobTest, TilesMergedEqualOneProcess) {
    const test::ScratchDir dir("render-tiles");
    const auto r = test::runOdibr(renderArgs(dir.path(), "--tiles 2x2"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("12 parts in the job"), std::string::npos) << r.out;
    test::expectSameFiles(outputOf(reference()), outputOf(dir.path()));

    // Holes are filled on the whole view at the merge, as one process fills them.
    const test::ScratchDir whole("render-filled"), tiled("render-filled-tiles");
    const std::string filled = "--method warp --inpaint depth";
    ASSERT_EQ(test::runOdibr(renderArgs(whole.path(), filled)).exit_code, 0);
    const auto t = test::runOdibr(renderArgs(tiled.path(), filled + " --tiles 3x2"));
    ASSERT_EQ(t.exit_code, 0) << t.err;
    test::expectSameFiles(outputOf(whole.path()), outputOf(tiled.path()));
}

TEST_F(RenderJobTest, MpiRanksEqualOneProcess) {
    if (std::system("command -v mpirun >/dev/null 2>&1") != 0) GTEST_SKIP() << "no mpirun";
    const test::ScratchDir dir("render-mpi"), log("render-mpi-log");
    // Open MPI refuses to start as root unless told that is intended (containers, CI).
    const std::string command =
        "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun -n 2 --oversubscribe " +
        std::string(ODIBR_BINARY) + " " + renderArgs(dir.path(), "--tiles 2x2") + " >" +
        (log / "out.txt").string() + " 2>&1";
    const int status = std::system(command.c_str());
    const std::string out = test::readText(log / "out.txt");
    if (out.find("built without MPI") != std::string::npos) GTEST_SKIP() << "built without MPI";
    ASSERT_EQ(status, 0) << out;
    EXPECT_NE(out.find("parts per MPI rank"), std::string::npos) << out;
    test::expectSameFiles(outputOf(reference()), outputOf(dir.path()));
}

TEST_F(RenderJobTest, KilledShardResumesToTheSameFiles) {
    const test::ScratchDir dir("render-killed");
    const bool killed =
        test::killOdibrWhen({"render", kInput, "--views", kViews, "--out", dir.path().string(),
                             "--tiles", "4x4", "--shard", "1/1"},
                            [&] { return partsIn(dir.path()) >= 4; });
    ASSERT_TRUE(killed) << "the run ended before it could be killed";
    const std::size_t done = partsIn(dir.path());
    EXPECT_GE(done, 4u);
    EXPECT_LT(done, 48u);
    EXPECT_FALSE(fs::exists(dir / "cameras.json"));
    // What a process killed while writing a part leaves behind.
    test::writeText(dir / "parts" / ".C1_yawm20_pitch15_r3c3.tmp-99999.exr", "half a file");

    const auto rerun = test::runOdibr(renderArgs(dir.path(), "--tiles 4x4 --shard 1/1"));
    ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
    EXPECT_NE(rerun.out.find(std::to_string(done) + " already done"), std::string::npos)
        << rerun.out;
    EXPECT_FALSE(fs::exists(dir / "parts"));
    test::expectSameFiles(outputOf(reference()), outputOf(dir.path()));
}

TEST_F(RenderJobTest, BadInputIsRefusedAndChangesNothing) {
    const test::ScratchDir dir("render-bad");
    ASSERT_EQ(test::runOdibr(renderArgs(dir.path(), "--tiles 2x2 --shard 1/2")).exit_code, 0);
    const auto before = test::filesIn(dir / "parts");

    const auto missing = test::runOdibr("render --merge --out " + dir.path().string());
    EXPECT_EQ(missing.exit_code, 2);
    EXPECT_NE(missing.err.find("6 of 12 parts are not finished"), std::string::npos) << missing.err;
    EXPECT_NE(missing.err.find("C0_yaw20_r1c0"), std::string::npos) << missing.err;

    const auto other = test::runOdibr(renderArgs(dir.path(), "--tiles 2x1 --shard 2/2"));
    EXPECT_EQ(other.exit_code, 2);
    EXPECT_NE(other.err.find("render-job.json: --tiles = [2,2]"), std::string::npos) << other.err;

    for (const std::string& bad : {std::string("--tiles 0x2"), std::string("--tiles 2by2"),
                                   std::string("--shard 4/3"), std::string("--tiles 257x1")}) {
        const auto r = test::runOdibr(renderArgs(dir.path(), bad));
        EXPECT_EQ(r.exit_code, 2) << bad;
        EXPECT_NE(r.err.find(bad.substr(0, bad.find(' '))), std::string::npos) << r.err;
    }
    const auto pattern = test::runOdibr(renderArgs(dir.path(), "--tiles 2x2 --debug disk-pattern"));
    EXPECT_EQ(pattern.exit_code, 2);
    EXPECT_NE(pattern.err.find("disk-pattern"), std::string::npos) << pattern.err;
    test::expectSameFiles(before, test::filesIn(dir / "parts"));
    EXPECT_FALSE(fs::exists(dir / "cameras.json"));
}

// A part that is not what its tile needs stops the merge before any view is written; removed
// and rendered again, the job merges to the single process's bytes.
TEST_F(RenderJobTest, AForeignPartStopsTheMergeBeforeAnyView) {
    const test::ScratchDir dir("render-foreign-part");
    for (const char* shard : {"1/2", "2/2"}) {
        ASSERT_EQ(
            test::runOdibr(renderArgs(dir.path(), std::string("--tiles 3x3 --shard ") + shard))
                .exit_code,
            0);
    }
    // Tile r0c0 is 85 × 85 pixels, r2c2 86 × 86.
    const fs::path parts = dir / "parts";
    fs::copy_file(parts / "C1_yawm20_pitch15_r0c0.exr", parts / "C1_yawm20_pitch15_r2c2.exr",
                  fs::copy_options::overwrite_existing);
    const auto merge = test::runOdibr("render --merge --out " + dir.path().string());
    EXPECT_EQ(merge.exit_code, 2);
    EXPECT_NE(merge.err.find("C1_yawm20_pitch15_r2c2.exr"), std::string::npos) << merge.err;
    EXPECT_NE(merge.err.find("85x85"), std::string::npos) << merge.err;
    EXPECT_EQ(test::filesIn(dir.path()).size(), 1u) << "only the job file";

    fs::remove(parts / "C1_yawm20_pitch15_r2c2.exr");
    ASSERT_EQ(test::runOdibr(renderArgs(dir.path(), "--tiles 3x3 --shard 2/2")).exit_code, 0);
    ASSERT_EQ(test::runOdibr("render --merge --out " + dir.path().string()).exit_code, 0);
    test::expectSameFiles(outputOf(reference()), outputOf(dir.path()));
}

// Frames of a video light field with moving views and a parallax layer, written as YUV: the
// parts of two shards, each view cut in six tiles, merge into the single process's files.
TEST(RenderJobVideo, TiledShardsOfAMovingVideoEqualOneProcess) {
    const test::ScratchDir dir("render-video");
    const std::string still = (dir / "still").string(), video = (dir / "video").string();
    ASSERT_EQ(test::runOdibr("synth --scene mirror --rig icosphere:1:0.4 --res 96 --fov 110 "
                             "--out " +
                             still)
                  .exit_code,
              0);
    ASSERT_EQ(
        test::runOdibr("convert " + still + " --to yuv --color-bits 10 --out " + video).exit_code,
        0);
    // Three frames of the still scene; the pose trace makes them differ.
    for (const auto& item : fs::directory_iterator(video)) {
        if (item.path().extension() != ".yuv") continue;
        const std::string frame = test::readText(item.path());
        test::writeText(item.path(), frame + frame + frame);
    }
    test::writeText(dir / "trace.csv",
                    "X,Y,Z,Yaw,Pitch,Roll\n0,0,0,0,0,0\n0.03,0,0.01,4,0,0\n0.06,0.02,0,8,2,1\n");
    const std::string args = "render " + video + " --views " + still +
                             "/gt/cameras.json --only F0_centre,F1_left,A_front --frames 0:3 "
                             "--poses " +
                             (dir / "trace.csv").string() + " --out-format yuv --out ";
    const auto single = test::runOdibr(args + (dir / "single").string());
    ASSERT_EQ(single.exit_code, 0) << single.err;
    const auto report = nlohmann::json::parse(test::readText(dir / "single" / "report.json"));
    EXPECT_GT(report.at("views").at(1).at("flagged_fraction").get<double>(), 0.01)
        << "the mirror should be rendered with its parallax layer";
    for (int i = 1; i <= 2; ++i) {
        const auto r = test::runOdibr(args + (dir / "parts").string() + " --tiles 2x3 --shard " +
                                      std::to_string(i) + "/2");
        ASSERT_EQ(r.exit_code, 0) << r.err;
    }
    ASSERT_EQ(test::runOdibr("render --merge --out " + (dir / "parts").string()).exit_code, 0);
    test::expectSameFiles(outputOf(dir / "single"), outputOf(dir / "parts"));
}

TEST(Tiling, TilesCoverTheViewOnceAndEvenly) {
    const Tiling t = parseTiling("3x4");
    EXPECT_EQ(t.count(), 12);
    std::vector<int> covered(37 * 22, 0);
    for (int i = 0; i < t.count(); ++i) {
        const PixelRect r = tileRect(t, 37, 22, i);
        EXPECT_GE(r.width(), 37 / 4);
        EXPECT_LE(r.width(), 37 / 4 + 1);
        EXPECT_GE(r.height(), 22 / 3);
        EXPECT_LE(r.height(), 22 / 3 + 1);
        for (int y = r.y0; y < r.y1; ++y) {
            for (int x = r.x0; x < r.x1; ++x) ++covered[std::size_t(y) * 37 + x];
        }
    }
    for (const int c : covered) EXPECT_EQ(c, 1);
    EXPECT_TRUE(parseTiling("").whole());
    EXPECT_THROW((void)tileRect(parseTiling("4x1"), 8, 3, 0), Error);
}

}  // namespace
}  // namespace odibr
