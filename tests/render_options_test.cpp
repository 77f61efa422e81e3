// The render options that change inputs, outputs and diagnostics, end to end on the sample.

#include <gtest/gtest.h>

#include <thread>

#include <nlohmann/json.hpp>

#include "odibr/image_io.h"
#include "test_support.h"

namespace odibr {
namespace {

namespace fs = std::filesystem;

const fs::path kSample = fs::path(ODIBR_SOURCE_DIR) / "data" / "classroom_front";

std::string renderCommand(const fs::path& out, const std::string& options) {
    return (kSample).string() + " --views " + (kSample / "gt" / "cameras.json").string() +
           " --out " + out.string() + " " + options;
}

std::vector<std::uint8_t> holeMask(const fs::path& file) {
    const Image mask = readImageFile(file).image;
    std::vector<std::uint8_t> holes(mask.pixelCount());
    for (std::size_t p = 0; p < holes.size(); ++p) holes[p] = mask.pixels[p * mask.channels] > 0.5f;
    return holes;
}

TEST(RenderOptions, InpaintFixEdgesAndDiskPattern) {
    const test::ScratchDir dir("render-options");
    const fs::path out = dir / "out";
    const test::CliResult run = test::runOdibr(
        "render " + renderCommand(out, "--inpaint depth --fix-edges --debug disk-pattern"));
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const nlohmann::json report = nlohmann::json::parse(test::readText(out / "report.json"));
    EXPECT_EQ(report["inpaint"], "depth");
    EXPECT_EQ(report["fix_edges"], true);
    EXPECT_EQ(report["debug"], nlohmann::json::array({"disk-pattern"}));
    EXPECT_GT(report["edge_fix"]["edge_pixels"].get<int>(), 0);
    EXPECT_GT(report["edge_fix"]["background_fixed"].get<int>(), 0);
    ASSERT_EQ(report["views"].size(), 3u);
    for (const auto& view : report["views"]) {
        const std::string name = view["name"];
        const std::vector<std::uint8_t> holes = holeMask(out / (name + "_holes.png"));
        std::size_t hole_count = 0;
        for (auto h : holes) hole_count += h;
        EXPECT_EQ(view["filled_pixels"].get<std::size_t>(), hole_count) << name;
        // CPU time of all threads: positive, and no more than the cores could give.
        EXPECT_GT(view["cpu_seconds"].get<double>(), 0.0) << name;
        EXPECT_LE(view["cpu_seconds"].get<double>(),
                  view["seconds"].get<double>() * std::thread::hardware_concurrency() + 0.05)
            << name;
        // Filled holes have depth; the mask still marks them.
        const Image depth = readImageFile(out / (name + "_depth.exr")).image;
        for (std::size_t p = 0; p < holes.size(); ++p) ASSERT_GT(depth.pixels[p], 0.0f) << name;
        const Image disks = readImageFile(out / (name + "_disks.png")).image;
        EXPECT_EQ(disks.width, 256);
        EXPECT_EQ(disks.channels, 3);
    }
}

// The pattern uses the render's own window: where it shows no window, the render has a hole.
TEST(RenderOptions, DiskPatternUsesTheRenderedRadius) {
    const test::ScratchDir dir("disk-radius");
    const fs::path out = dir / "out";
    const test::CliResult run = test::runOdibr(
        "render " + renderCommand(out, "--only A_front --radius 0.1 --debug disk-pattern"));
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const nlohmann::json report = nlohmann::json::parse(test::readText(out / "report.json"));
    EXPECT_EQ(report["inpaint"], "depth");
    EXPECT_EQ(report["fix_edges"], false);
    const Image disks = readImageFile(out / "A_front_disks.png").image;
    const std::vector<std::uint8_t> holes = holeMask(out / "A_front_holes.png");
    std::size_t black = 0, black_not_hole = 0, coloured = 0;
    for (std::size_t p = 0; p < holes.size(); ++p) {
        const float* c = &disks.pixels[3 * p];
        if (c[0] == 0 && c[1] == 0 && c[2] == 0) {
            ++black;
            black_not_hole += !holes[p];
        } else {
            ++coloured;
        }
    }
    EXPECT_GT(black, 100u);
    EXPECT_GT(coloured, 100u);
    EXPECT_LE(black_not_hole, black / 200);  // float against double at the disks' rims
}

TEST(RenderOptions, BadValuesExitTwo) {
    const test::ScratchDir dir("render-options-bad");
    for (const std::string option : {"--inpaint blur", "--debug disks"}) {
        const test::CliResult run = test::runOdibr("render " + renderCommand(dir / "out", option));
        EXPECT_EQ(run.exit_code, 2) << option;
        EXPECT_NE(run.err.find(option.substr(0, option.find(' '))), std::string::npos) << run.err;
        EXPECT_NE(run.err.find(option.substr(option.find(' ') + 1)), std::string::npos) << run.err;
        EXPECT_FALSE(fs::exists(dir / "out")) << option;
    }
}

}  // namespace
}  // namespace odibr
