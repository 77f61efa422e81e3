// Faults put into inputs on purpose (input_faults.h): each fault does what it says and no more,
// is seeded, and leaves the ground truth exact; synth and convert record what they put in.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "hard_case_support.h"
#include "odibr/error.h"
#include "odibr/image.h"
#include "odibr/input_faults.h"
#include "test_support.h"

namespace odibr {
namespace {

namespace fs = std::filesystem;
using namespace test;

// A 64² camera facing a step: the left half at 1 m, the right half at 2 m.
View stepView() {
    View v;
    v.entry.camera = perspectiveView(cameraSettings(64, 64, 60), Vec3d::Zero(), {});
    v.entry.camera.depth_near = 0.5, v.entry.camera.depth_far = 10;
    v.color = Image(64, 64, 3, 0.4f);
    v.depth = Image(64, 64, 1);
    for (int y = 0; y < 64; ++y) {
        for (int x = 0; x < 64; ++x) v.depth.at(x, y) = x < 32 ? 1.0f : 2.0f;
    }
    v.depth.at(3, 3) = 0;  // no depth
    return v;
}

std::string bytesOf(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(InputFaults, NoneChangesNothing) {
    View v = stepView();
    applyInputFaults(v, 4, 0, InputFaults{});
    EXPECT_EQ(v.depth.pixels, stepView().depth.pixels);
    EXPECT_EQ(v.color.pixels, stepView().color.pixels);
}

// Soft edges: across the step the inverse depth becomes a ramp (pixels beside it in between),
// far from it nothing moves, and a pixel without depth stays without.
TEST(InputFaults, DepthBlurMakesARampAtTheEdgeOnly) {
    InputFaults f;
    f.depth_blur_px = 1.5;
    View v = stepView();
    applyInputFaults(v, 0, 0, f);
    for (int y = 10; y < 54; ++y) {
        EXPECT_GT(v.depth.at(31, y), 1.05f) << y;
        EXPECT_LT(v.depth.at(32, y), 1.95f) << y;
        EXPECT_NEAR(v.depth.at(20, y), 1.0f, 1e-6) << y;
        EXPECT_NEAR(v.depth.at(44, y), 2.0f, 1e-6) << y;
    }
    EXPECT_EQ(v.depth.at(3, 3), 0.0f);
}

// Noise of the relative size asked for; quantisation to at most N levels within half a level of
// inverse depth; the shift only for every k-th camera; colour noise of the size asked for.
TEST(InputFaults, NoiseLevelsShiftAndColourNoiseAreWhatTheySay) {
    InputFaults noise;
    noise.depth_noise = 0.01;
    View v = stepView();
    applyInputFaults(v, 0, 0, noise);
    double sum = 0, squares = 0;
    std::size_t n = 0;
    for (int y = 0; y < 64; ++y) {
        for (int x = 0; x < 32; ++x) {
            if (v.depth.at(x, y) == 0) continue;
            const double e = v.depth.at(x, y) - 1.0;
            sum += e, squares += e * e, ++n;
        }
    }
    const double mean = sum / double(n);
    EXPECT_NEAR(mean, 0.0, 0.001);
    EXPECT_NEAR(std::sqrt(squares / double(n) - mean * mean), 0.01, 0.001);

    InputFaults levels;
    levels.depth_levels = 16;
    View q = stepView();
    for (int x = 0; x < 64; ++x) q.depth.at(x, 40) = float(0.6 + 0.1 * x);
    applyInputFaults(q, 0, 0, levels);
    std::set<float> seen;
    const double step = (1 / 0.5 - 1 / 10.0) / 15;
    for (int x = 0; x < 64; ++x) {
        seen.insert(q.depth.at(x, 40));
        EXPECT_LE(std::abs(1 / q.depth.at(x, 40) - 1 / (0.6 + 0.1 * x)), 0.5 * step + 1e-6) << x;
    }
    EXPECT_LE(seen.size(), 16u);

    InputFaults shift;
    shift.depth_shift_every = 3;
    for (const std::size_t index : {0, 1, 2, 5}) {
        View s = stepView();
        applyInputFaults(s, index, 0, shift);
        const bool shifted = index == 2 || index == 5;
        EXPECT_EQ(s.depth.at(32, 20), shifted ? 1.0f : 2.0f) << index;
        EXPECT_EQ(s.depth.at(33, 20), 2.0f) << index;
    }

    InputFaults colour;
    colour.color_noise = 0.02;
    View c = stepView();
    applyInputFaults(c, 0, 0, colour);
    double csum = 0, csquares = 0;
    for (const float value : c.color.pixels) {
        const double e = linearToSrgb(value) - linearToSrgb(0.4f);
        csum += e, csquares += e * e;
    }
    const double cn = double(c.color.pixels.size());
    EXPECT_NEAR(std::sqrt(csquares / cn - (csum / cn) * (csum / cn)), 0.02, 0.002);
    EXPECT_EQ(c.depth.pixels, stepView().depth.pixels) << "colour noise leaves depth";
}

TEST(InputFaults, SeededAndRefusedWhenMeaningless) {
    InputFaults f;
    f.depth_noise = 0.01;
    View a = stepView(), b = stepView(), c = stepView();
    applyInputFaults(a, 1, 0, f);
    applyInputFaults(b, 1, 0, f);
    f.seed = 2;
    applyInputFaults(c, 1, 0, f);
    EXPECT_EQ(a.depth.pixels, b.depth.pixels);
    EXPECT_NE(a.depth.pixels, c.depth.pixels);
    for (const auto& [field, faults] : std::vector<std::pair<std::string, InputFaults>>{
             {"depth_levels", InputFaults{0, 0, 1, 0, 0, 1}},
             {"depth_noise", InputFaults{0, -0.1, 0, 0, 0, 1}},
             {"depth_blur_px", InputFaults{std::nan(""), 0, 0, 0, 0, 1}}}) {
        try {
            validate(faults);
            ADD_FAILURE() << field << " accepted";
        } catch (const Error& e) {
            EXPECT_EQ(e.field(), field);
        }
    }
}

// synth puts the faults into the rig's inputs only and records them; convert does the same to a
// light field one already has.
TEST(InputFaults, SynthAndConvertRecordThemAndKeepTheTruthExact) {
    const ScratchDir dir("input-faults");
    const std::string synth =
        "synth --scene room --rig icosphere:1:0.3 --res 32 --samples 1 "
        "--gt centre --out ";
    const auto exact = runOdibr(synth + (dir / "exact").string());
    ASSERT_EQ(exact.exit_code, 0) << exact.err;
    const std::string faults =
        " --depth-blur 1.5 --depth-noise 0.005 --depth-levels 1024 "
        "--depth-shift-every 5 --color-noise 0.01 --fault-seed 7";
    const auto faulty = runOdibr(synth + (dir / "faulty").string() + faults);
    ASSERT_EQ(faulty.exit_code, 0) << faulty.err;
    EXPECT_FALSE(fs::exists(dir / "exact" / kInputFaultsFile));
    const nlohmann::json recorded =
        nlohmann::json::parse(readText(dir / "faulty" / kInputFaultsFile));
    EXPECT_EQ(recorded.at("depth_levels"), 1024);
    EXPECT_EQ(recorded.at("seed"), 7);
    EXPECT_DOUBLE_EQ(recorded.at("depth_blur_px").get<double>(), 1.5);
    for (const auto& e : fs::directory_iterator(dir / "exact" / "gt")) {
        const std::string name = e.path().filename().string();
        EXPECT_TRUE(bytesOf(e.path()) == bytesOf(dir / "faulty" / "gt" / name)) << name;
    }
    EXPECT_FALSE(bytesOf(dir / "exact" / "v000_depth.exr") ==
                 bytesOf(dir / "faulty" / "v000_depth.exr"));

    const auto converted = runOdibr("convert " + (dir / "exact").string() + " --to exr --out " +
                                    (dir / "converted").string() + faults);
    ASSERT_EQ(converted.exit_code, 0) << converted.err;
    EXPECT_EQ(nlohmann::json::parse(readText(dir / "converted" / kInputFaultsFile)), recorded);
    const auto bad = runOdibr(synth + (dir / "bad").string() + " --depth-levels 1");
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.err.find("--depth-levels"), std::string::npos) << bad.err;
    EXPECT_FALSE(fs::exists(dir / "bad"));
}

}  // namespace
}  // namespace odibr
