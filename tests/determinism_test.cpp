// Determinism: the same bytes for any thread count and any input order, from `odibr render`
// and in memory, on both renderers.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <random>

#include "hard_case_support.h"
#include "odibr/lightfield.h"

namespace odibr {
namespace {

namespace fs = std::filesystem;
using namespace test;

const std::filesystem::path kSample =
    std::filesystem::path(ODIBR_SOURCE_DIR) / "data" / "classroom_front";

// Output does not depend on the number of threads.
TEST(Renderers, ByteIdenticalForAnyThreadCount) {
    const LightField lf = loadLightField(kSample);
    const LightField gt = loadLightField(kSample / "gt", {"C1_yawm20_pitch15"});
    const Camera& view = gt.views.front().camera();
    for (const std::string method : {"ray", "warp"}) {
        std::vector<Film> films;
        for (const int threads : {1, 2, 5}) {
            const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
            const auto renderer = rendererFor(method, lf, blendFor(lf, {view}));
            films.push_back(renderer->render(view));
        }
        for (std::size_t k = 1; k < films.size(); ++k) {
            EXPECT_EQ(films[k].rgb.pixels, films[0].rgb.pixels) << method;
            EXPECT_EQ(films[k].depth.pixels, films[0].depth.pixels) << method;
            EXPECT_EQ(films[k].holes, films[0].holes) << method;
        }
    }
}

const std::vector<std::string> kViewNames = {"centre", "off"};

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

}  // namespace
}  // namespace odibr
