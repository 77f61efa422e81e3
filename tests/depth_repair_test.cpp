// Depth repair: soft (estimated) depth edges are found and each ramp pixel given the depth of
// the side its colour belongs to; exact depth is recognised and left as it is.

#include "odibr/depth_repair.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "hard_case_support.h"
#include "odibr/input_faults.h"
#include "odibr/render.h"
#include "test_support.h"

namespace odibr {
namespace {

namespace fs = std::filesystem;
using namespace test;

constexpr int kSize = 64;

// A 64² camera facing a step: a red foreground at 1 m on the left, a blue background on the
// right whose inverse depth is planar and slanted (from 0.5 to 0.3 m⁻¹ down the image).
View stepView() {
    View v;
    v.entry.camera = perspectiveView(cameraSettings(kSize, kSize, 60), Vec3d::Zero(), {});
    v.entry.camera.name = "step";
    v.entry.camera.depth_near = 0.5, v.entry.camera.depth_far = 10;
    v.color = Image(kSize, kSize, 3);
    v.depth = Image(kSize, kSize, 1);
    for (int y = 0; y < kSize; ++y) {
        for (int x = 0; x < kSize; ++x) {
            const bool front = x < kSize / 2;
            v.depth.at(x, y) = front ? 1.0f : 1.0f / (0.5f - 0.2f * float(y) / kSize);
            v.color.at(x, y, 0) = front ? 0.6f : 0.05f;
            v.color.at(x, y, 1) = 0.1f;
            v.color.at(x, y, 2) = front ? 0.05f : 0.6f;
        }
    }
    return v;
}

LightField oneView(View v) {
    LightField lf;
    lf.views.push_back(std::move(v));
    return lf;
}

TEST(DepthRepair, RampPixelsTakeTheDepthOfTheSideTheirColourBelongsTo) {
    const View exact = stepView();
    InputFaults blur;
    blur.depth_blur_px = 1.5;
    LightField soft = oneView(stepView());
    applyInputFaults(soft.views[0], 0, 0, blur);
    const Image blurred = soft.views[0].depth;

    const std::vector<DepthRepairStats> stats = repairDepth(soft);
    ASSERT_EQ(stats.size(), 1u);
    EXPECT_TRUE(stats[0].repaired) << "sharp share " << stats[0].sharpShare();
    EXPECT_LT(stats[0].sharpShare(), 0.1);
    const Image& repaired = soft.views[0].depth;
    std::size_t ramp = 0, right = 0;
    for (std::size_t p = 0; p < exact.depth.pixels.size(); ++p) {
        const float truth = exact.depth.pixels[p];
        if (std::abs(blurred.pixels[p] / truth - 1) > 0.01f) {
            ++ramp;
            right += std::abs(repaired.pixels[p] / truth - 1) <= 0.01f;
        }
        const int x = int(p % kSize);
        if (std::abs(x - kSize / 2) > 8) {
            EXPECT_EQ(repaired.pixels[p], blurred.pixels[p]) << "pixel " << p << " off the ramp";
        }
    }
    ASSERT_GT(ramp, std::size_t(2 * kSize));
    EXPECT_GE(double(right), 0.95 * double(ramp)) << right << " of " << ramp << " ramp pixels";
}

TEST(DepthRepair, ExactStepsAreRecognisedAndLeftAsTheyAre) {
    LightField lf = oneView(stepView());
    const Image before = lf.views[0].depth;
    const std::vector<DepthRepairStats> stats = repairDepth(lf);
    EXPECT_FALSE(stats[0].repaired);
    EXPECT_GE(stats[0].steps, std::size_t(kSize));
    EXPECT_EQ(stats[0].sharpShare(), 1.0);
    EXPECT_EQ(lf.views[0].depth.pixels, before.pixels);

    // Noise and quantisation alone leave the steps sharp.
    InputFaults noisy;
    noisy.depth_noise = 0.005;
    noisy.depth_levels = 1024;
    applyInputFaults(lf.views[0], 0, 0, noisy);
    const std::vector<DepthRepairStats> again = repairDepth(lf);
    EXPECT_FALSE(again[0].repaired) << "sharp share " << again[0].sharpShare();
    EXPECT_NEAR(again[0].noise, 0.005, 0.002);

    // Off is off, even for soft edges.
    LightField soft = oneView(stepView());
    InputFaults blur;
    blur.depth_blur_px = 2;
    applyInputFaults(soft.views[0], 0, 0, blur);
    const Image blurred = soft.views[0].depth;
    DepthRepairSettings off;
    off.mode = DepthRepair::Off;
    EXPECT_FALSE(repairDepth(soft, off)[0].repaired);
    EXPECT_EQ(soft.views[0].depth.pixels, blurred.pixels);
}

// Exact depth where two steeply slanted planes meet (a wall seen at a grazing angle beside a
// step, whose inverse depth changes by a fifth of the step from pixel to pixel): the step still
// lies between two pixels, each side straight, and nothing is repaired.
TEST(DepthRepair, ExactStepsBetweenSteepPlanesAreSharp) {
    View v = stepView();
    for (int y = 0; y < kSize; ++y) {
        for (int x = 0; x < kSize; ++x) {
            const float inverse =
                x < kSize / 2 ? 1.6f - 0.02f * float(x) : 0.85f - 0.02f * float(x - kSize / 2);
            v.depth.at(x, y) = 1.0f / inverse;
        }
    }
    LightField lf = oneView(v);
    const Image before = lf.views[0].depth;
    const std::vector<DepthRepairStats> stats = repairDepth(lf);
    EXPECT_GE(stats[0].steps, std::size_t(kSize));
    EXPECT_EQ(stats[0].sharpShare(), 1.0);
    EXPECT_FALSE(stats[0].repaired);
    EXPECT_EQ(lf.views[0].depth.pixels, before.pixels);

    // The same step blurred is soft: its sides bend.
    InputFaults blur;
    blur.depth_blur_px = 1.0;
    applyInputFaults(lf.views[0], 0, 0, blur);
    EXPECT_LT(repairDepth(lf)[0].sharpShare(), 0.1);
}

// A render's inputs: the same light field, not a copy, where nothing is to be repaired.
TEST(DepthRepair, InputsWithoutSoftEdgesAreTheLightFieldItself) {
    const auto exact = std::make_shared<const LightField>(oneView(stepView()));
    InputConditioning found;
    EXPECT_EQ(inputsFor(exact, RenderOptions{}, &found).get(), exact.get());
    ASSERT_EQ(found.depth_repair.size(), 1u);
    EXPECT_FALSE(found.depth_repair[0].repaired);

    LightField soft = oneView(stepView());
    InputFaults blur;
    blur.depth_blur_px = 1.5;
    applyInputFaults(soft.views[0], 0, 0, blur);
    const auto shared = std::make_shared<const LightField>(soft);
    const auto repaired = inputsFor(shared, RenderOptions{}, &found);
    EXPECT_NE(repaired.get(), shared.get());
    EXPECT_TRUE(found.depth_repair[0].repaired);
    EXPECT_EQ(shared->views[0].depth.pixels, soft.views[0].depth.pixels) << "input changed";
}

// A synthetic light field of thin objects before a room, its inputs' depth blurred (σ 1.5 px):
// rendered with the repair, every gt view is closer to the truth than without it (by 1.9 dB
// on average when this was written), and the output depth's median error is smaller; the
// exact light field renders byte-identically either way.
TEST(DepthRepair, SoftEdgedLightFieldRendersCloserToTheTruth) {
    ScratchDir dir("depth-repair");
    const fs::path exact = dir / "exact", soft = dir / "soft", gt = dir / "exact" / "gt";
    const auto run = [](const std::string& arguments) {
        const CliResult r = runOdibr(arguments);
        EXPECT_EQ(r.exit_code, 0) << arguments << "\n" << r.err;
    };
    run("synth --scene thin --rig icosphere:2:0.4 --res 96 --samples 2 --gt rings --out " +
        exact.string());
    run("convert " + exact.string() + " --to exr --depth-blur 1.5 --out " + soft.string());
    const auto renderAndEval = [&](const fs::path& lf, const std::string& mode) {
        const fs::path out = dir / (lf.filename().string() + "-" + mode);
        run("render " + lf.string() + " --views " + gt.string() + " --out " + out.string() +
            " --depth-repair " + mode);
        run("eval " + out.string() + " " + gt.string() + " --json " + (dir / "eval.json").string());
        return nlohmann::json::parse(readText(dir / "eval.json"));
    };
    const nlohmann::json off = renderAndEval(soft, "off");
    const nlohmann::json repaired = renderAndEval(soft, "auto");
    const auto report = nlohmann::json::parse(readText(dir / "soft-auto" / "report.json"));
    EXPECT_EQ(report["depth_repair"]["mode"], "auto");
    EXPECT_GT(report["depth_repair"]["seconds"].get<double>(), 0);
    int repaired_inputs = 0;
    for (const auto& input : report["depth_repair"]["inputs"]) {
        repaired_inputs += input["repaired"].get<bool>();
    }
    EXPECT_GE(repaired_inputs, 8) << report["depth_repair"].dump();
    ASSERT_EQ(off["views"].size(), repaired["views"].size());
    for (std::size_t i = 0; i < off["views"].size(); ++i) {
        EXPECT_GT(repaired["views"][i]["psnr_valid"].get<double>(),
                  off["views"][i]["psnr_valid"].get<double>())
            << repaired["views"][i]["name"];
    }
    EXPECT_GT(repaired["mean"]["psnr_valid"].get<double>(),
              off["mean"]["psnr_valid"].get<double>() + 1.0);
    EXPECT_LT(repaired["mean"]["depth_rel_median"].get<double>(),
              off["mean"]["depth_rel_median"].get<double>());

    (void)renderAndEval(exact, "off");
    (void)renderAndEval(exact, "auto");
    const auto notReport = [](const std::string& name) { return name == "report.json"; };
    expectSameFiles(filesIn(dir / "exact-off", notReport), filesIn(dir / "exact-auto", notReport));
}

TEST(DepthRepair, CommandLineRefusesAnUnknownMode) {
    const auto r = runOdibr("render x --views y --out z --depth-repair maybe");
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.err.find("--depth-repair"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace odibr
