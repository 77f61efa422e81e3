// What a new user meets first: camera files that the MPEG tools (RVS, TMIV) read as they are,
// the command line's defaults equal to the library's, whole images by default, and a binary
// that says its version and lists its subcommands.

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "odibr/camera_json.h"
#include "odibr/render.h"
#include "test_support.h"

namespace odibr {
namespace {

namespace fs = std::filesystem;
using namespace test;
using nlohmann::json;

const fs::path kSample = fs::path(ODIBR_SOURCE_DIR) / "data" / "classroom_front";

std::string bytesOf(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The keys RVS v4.0 requires of every camera (its JsonParser and Parameters), as odibr wrote
// them: Depthmap 1, Background, ColorSpace "YUV420" (for image files too), DepthColorSpace,
// both bit depths, Depth_range, Resolution, Projection spelled as RVS does, and its intrinsics;
// the file's Version 2.x, 3.x or 4.x.
::testing::AssertionResult readableByRvs(const fs::path& file) {
    const json doc = json::parse(readText(file));
    const std::string version = doc.value("Version", "");
    if (version.empty() || version[0] < '2' || version[0] > '4' || version[1] != '.') {
        return ::testing::AssertionFailure() << file << ": Version " << version;
    }
    for (const json& c : doc.at("cameras")) {
        const std::string name = c.value("Name", "?");
        const auto fail = [&](const std::string& what) {
            return ::testing::AssertionFailure() << file << ", camera " << name << ": " << what;
        };
        if (c.value("Depthmap", 0) != 1) return fail("Depthmap is not 1");
        if (!c.contains("Background")) return fail("no Background");
        if (c.value("ColorSpace", "") != "YUV420") return fail("ColorSpace is not YUV420");
        const std::string depth_space = c.value("DepthColorSpace", "");
        if (depth_space != "YUV420" && depth_space != "YUV400") return fail("no DepthColorSpace");
        for (const char* key : {"BitDepthColor", "BitDepthDepth", "Depth_range", "Resolution",
                                "Position", "Rotation"}) {
            if (!c.contains(key)) return fail(std::string("no ") + key);
        }
        const std::string projection = c.value("Projection", "");
        if (projection == "Perspective") {
            if (!c.contains("Focal") || !c.contains("Principle_point")) return fail("intrinsics");
        } else if (projection == "Equirectangular") {
            if (!c.contains("Hor_range") || !c.contains("Ver_range")) return fail("ranges");
        } else {
            return fail("Projection " + projection);
        }
    }
    return ::testing::AssertionSuccess();
}

// Every camera file odibr writes: rig, synth (inputs and gt), render, convert, extend.
TEST(CameraFiles, EveryCommandWritesCamerasRvsReads) {
    const ScratchDir dir("rvs-keys");
    const auto run = [&](const std::string& arguments) {
        const auto r = runOdibr(arguments);
        EXPECT_EQ(r.exit_code, 0) << arguments << "\n" << r.err;
    };
    run("rig icosphere:1:0.3 --res 32 --out " + (dir / "rig.json").string());
    run("rig icosphere:1:0.3 --res 32 --projection erp --out " + (dir / "erp.json").string());
    run("synth --scene room --rig icosphere:1:0.3 --res 32 --samples 1 --gt centre --out " +
        (dir / "lf").string());
    run("render " + (dir / "lf").string() + " --views " +
        (dir / "lf" / "gt" / "cameras.json").string() + " --out " + (dir / "render").string());
    run("convert " + (dir / "lf").string() + " --to png --out " + (dir / "png").string());
    run("convert " + (dir / "lf").string() + " --to yuv --out " + (dir / "yuv").string());
    run("extend " + (dir / "lf").string() +
        " --volume sphere:0.02 --max-dist 0.02 --res 32x16 --quiet --out " +
        (dir / "ext").string());
    for (const fs::path& file : {dir / "rig.json", dir / "erp.json", dir / "lf" / "cameras.json",
                                 dir / "lf" / "gt" / "cameras.json",
                                 dir / "render" / "cameras.json", dir / "png" / "cameras.json",
                                 dir / "yuv" / "cameras.json", dir / "ext" / "cameras.json"}) {
        EXPECT_TRUE(readableByRvs(file));
    }
}

// `odibr render` with no options renders what the library renders with RenderOptions{}: the
// command line keeps no defaults of its own. Holes are filled by default and still marked.
TEST(CliDefaults, RenderWithoutOptionsIsTheLibrarysDefaultRender) {
    const ScratchDir dir("cli-defaults");
    const fs::path views = kSample / "gt" / "cameras.json";
    const auto r = runOdibr("render " + kSample.string() + " --views " + views.string() +
                            " --only C1_yawm20_pitch15 --out " + (dir / "cli").string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    FolderRender request;
    request.light_field = kSample;
    for (const CameraEntry& e : readCameraList(views).cameras) {
        if (e.camera.name == "C1_yawm20_pitch15") request.views.push_back(e);
    }
    ASSERT_EQ(request.views.size(), 1u);
    request.out = dir / "library";
    const RenderReport report = renderToFolder(request, RenderOptions{});
    ASSERT_EQ(report.views.size(), 1u);
    EXPECT_GT(report.views[0].filled_pixels, 0u) << "holes are filled by default";
    for (const std::string suffix : {".png", "_depth.exr", "_holes.png"}) {
        const std::string file = "C1_yawm20_pitch15" + suffix;
        EXPECT_TRUE(bytesOf(dir / "cli" / file) == bytesOf(dir / "library" / file)) << file;
    }
}

// The binary says its version, lists its subcommands when given none, and names a wrong one.
TEST(CliDefaults, VersionUsageAndUnknownSubcommands) {
    const auto version = runOdibr("--version");
    EXPECT_EQ(version.exit_code, 0);
    EXPECT_EQ(version.out.rfind("odibr ", 0), 0u) << version.out;
    const auto none = runOdibr("");
    EXPECT_EQ(none.exit_code, 2);
    EXPECT_NE(none.err.find("Subcommands:"), std::string::npos) << none.err;
    EXPECT_NE(none.err.find("render"), std::string::npos) << none.err;
    const auto wrong = runOdibr("rendr x");
    EXPECT_EQ(wrong.exit_code, 2);
    EXPECT_NE(wrong.err.find("unknown subcommand 'rendr'"), std::string::npos) << wrong.err;
    EXPECT_NE(wrong.err.find("render"), std::string::npos) << wrong.err;
}

// An input name that names no camera is refused by analyze as by render, naming it.
TEST(CliDefaults, UnknownInputNamesAreRefused) {
    const ScratchDir dir("unknown-inputs");
    const std::string views = (kSample / "gt" / "cameras.json").string();
    for (const std::string& command :
         {"analyze " + kSample.string() + " --inputs V001 --out " + (dir / "a").string(),
          "render " + kSample.string() + " --views " + views + " --inputs V001 --out " +
              (dir / "r").string()}) {
        const auto r = runOdibr(command);
        EXPECT_EQ(r.exit_code, 2) << command;
        EXPECT_NE(r.err.find("V001"), std::string::npos) << r.err;
    }
    EXPECT_FALSE(fs::exists(dir / "a"));
}

// Where a request cannot mean what it says, the message says what would: a views folder stands
// for its cameras.json; --shard auto outside a Slurm array, an unknown gt spec and too many
// frames each name the valid forms or counts.
TEST(CliDefaults, MessagesNameWhatWouldWork) {
    const ScratchDir dir("messages");
    const std::string render = "render " + kSample.string() + " --only A_front ";
    const auto folder = runOdibr(render + "--views " + (kSample / "gt").string() + " --out " +
                                 (dir / "folder").string());
    EXPECT_EQ(folder.exit_code, 0) << folder.err;
    ::unsetenv("SLURM_ARRAY_TASK_ID");
    ::unsetenv("SLURM_ARRAY_TASK_COUNT");
    const auto shard = runOdibr(render + "--views " + (kSample / "gt").string() +
                                " --shard auto --out " + (dir / "shard").string());
    EXPECT_EQ(shard.exit_code, 2);
    EXPECT_NE(shard.err.find("name the shard as I/N"), std::string::npos) << shard.err;
    const auto bogus =
        runOdibr("synth --scene room --rig icosphere:1:0.3 --res 16 --gt bogus --out " +
                 (dir / "synth").string());
    EXPECT_EQ(bogus.exit_code, 2);
    EXPECT_NE(bogus.err.find("centre, rings, facing, none"), std::string::npos) << bogus.err;
    const auto frames = runOdibr(render + "--views " + (kSample / "gt").string() +
                                 " --frames 0:2 --out " + (dir / "frames").string());
    EXPECT_EQ(frames.exit_code, 2);
    EXPECT_NE(frames.err.find("has 1 frame"), std::string::npos) << frames.err;
    EXPECT_EQ(frames.err.find("1 frames"), std::string::npos) << frames.err;
}

}  // namespace
}  // namespace odibr
