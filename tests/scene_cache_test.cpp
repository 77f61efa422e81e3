// The surfel-scene cache (ray/scene_cache) and the memory budget of `odibr render`: scenes are
// built once and shared, evicted least recently used first when a budget is reached, and a
// request that cannot fit is refused with the bytes it needs.

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <nlohmann/json.hpp>

#include "hard_case_support.h"
#include "odibr/error.h"
#include "odibr/lightfield.h"
#include "ray/ray_renderer.h"
#include "ray/scene_cache.h"

namespace odibr {
namespace {

namespace fs = std::filesystem;
using namespace test;

// Three 32² cameras that see the plane everywhere: 1024 valid pixels each, so each scene is
// estimated at 1024 × (64 + 5) + 4096 bytes (surfels and per-pixel maps) before it is built.
constexpr std::size_t kEstimate = 1024 * (64 + 5) + 4096;

LightField threeCameras() {
    std::vector<Camera> rig = frontRig(cameraSettings(32, 32, 60));
    rig.resize(3);
    return synthLightField(makeScene("plane"), rig, 1);
}

// The first request builds a scene; later ones share it, in the order asked for.
TEST(SceneCache, AcquireBuildsOnceAndCaches) {
    const LightField lf = threeCameras();
    SceneCache cache(lf, Vec3d::Zero(), {}, std::size_t(1) << 30);
    EXPECT_EQ(cache.estimateBytes(0), kEstimate);
    EXPECT_EQ(cache.bytesNeeded({0, 2}), 2 * kEstimate);
    const auto first = cache.acquire({0, 2});
    ASSERT_EQ(first.size(), 2u);
    EXPECT_EQ(first[0]->surfels().size(), 1024u);
    EXPECT_EQ(cache.stats().builds, 2u);
    const auto again = cache.acquire({2, 0});
    EXPECT_EQ(again[0], first[1]);
    EXPECT_EQ(again[1], first[0]);
    EXPECT_EQ(cache.stats().builds, 2u);
    // Built scenes count as built, the others as estimated.
    EXPECT_EQ(cache.bytesNeeded({0, 1}), first[0]->bytes() + kEstimate);
    (void)cache.acquire({1});
    const SceneCache::Stats stats = cache.stats();
    EXPECT_EQ(stats.builds, 3u);
    EXPECT_EQ(stats.evictions, 0u);
    EXPECT_EQ(stats.surfels, 3u * 1024);
    EXPECT_EQ(stats.bytes_resident, cache.bytesNeeded({0, 1, 2}));
    EXPECT_EQ(stats.bytes_peak, stats.bytes_resident);
}

// A budget of two estimates: with scenes 0 and 1 resident and 0 used last, scene 2 evicts
// scene 1, the least recently used, and nothing else; asking for 1 again rebuilds it.
TEST(SceneCache, EvictsTheLeastRecentlyUsedUnderABudget) {
    const LightField lf = threeCameras();
    const std::size_t budget = 2 * kEstimate;
    SceneCache cache(lf, Vec3d::Zero(), {}, budget);
    const auto zero = cache.acquire({0})[0];
    const auto one = cache.acquire({1})[0];
    // Estimates are conservative, and two built scenes leave no room for a third estimate.
    ASSERT_LE(zero->bytes(), kEstimate);
    ASSERT_GT(zero->bytes() + one->bytes() + kEstimate, budget);
    EXPECT_EQ(cache.acquire({0})[0], zero);
    (void)cache.acquire({2});
    EXPECT_EQ(cache.stats().evictions, 1u);
    EXPECT_EQ(cache.acquire({0})[0], zero);
    EXPECT_EQ(cache.stats().builds, 3u);
    const auto rebuilt = cache.acquire({1})[0];
    EXPECT_NE(rebuilt, one);
    EXPECT_EQ(rebuilt->surfels().centres, one->surfels().centres);
    const SceneCache::Stats stats = cache.stats();
    EXPECT_EQ(stats.builds, 4u);
    EXPECT_EQ(stats.evictions, 2u);  // scene 2 made room, 0 being the more recent
    EXPECT_LE(stats.bytes_peak, budget);
    EXPECT_EQ(cache.acquire({2}).size(), 1u);
    EXPECT_EQ(cache.stats().builds, 5u);
}

// Scenes a request needs are never evicted for it, even when they are the oldest.
TEST(SceneCache, NeverEvictsWhatTheRequestNeeds) {
    const LightField lf = threeCameras();
    SceneCache cache(lf, Vec3d::Zero(), {}, 2 * kEstimate);
    const auto zero = cache.acquire({0})[0];
    (void)cache.acquire({1});
    const auto both = cache.acquire({0, 2});
    EXPECT_EQ(both[0], zero);
    EXPECT_EQ(cache.stats().evictions, 1u);
    EXPECT_EQ(cache.bytesNeeded({1}), kEstimate);  // 1 went, not 0
}

// A request beyond the budget throws before anything is built, naming the budget and the
// bytes needed; a budget of exactly those bytes fits.
TEST(SceneCache, RequireFitsThrowsNamingTheBytes) {
    const LightField lf = threeCameras();
    const SceneCache small(lf, Vec3d::Zero(), {}, 1024);
    EXPECT_FALSE(small.fits({0}));
    try {
        small.requireFits({0, 1}, "view 'v1'");
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.field(), "max_memory_bytes");
        EXPECT_EQ(e.value(), "1.0 KiB");
        EXPECT_EQ(e.reason(),
                  "view 'v1' needs 149504 bytes (146.0 KiB) for the surfel scenes of 2 cameras; "
                  "raise the memory budget or use fewer inputs");
    }
    SceneCache exact(lf, Vec3d::Zero(), {}, kEstimate);
    EXPECT_TRUE(exact.fits({2}));
    EXPECT_NO_THROW(exact.requireFits({2}, "view 'v2'"));
    try {
        (void)exact.acquire({1, 2});
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.value(), "73.0 KiB");
        EXPECT_NE(e.reason().find("a view needs 149504 bytes"), std::string::npos) << e.reason();
    }
    EXPECT_EQ(exact.stats().builds, 0u);
}

// Views beside three different cameras of the rig, each needing only the scenes of the
// cameras whose disks it can look through.
std::vector<Camera> viewsBesideCameras(const std::vector<int>& cameras) {
    const std::vector<Camera> rig = frontRig(cameraSettings(32, 32));
    std::vector<Camera> views;
    for (int c : cameras) {
        views.push_back(makeCamera(
            cameraSettings(32, 32, 60), "beside" + std::to_string(views.size()),
            rig[c].C + Vec3d(0.001, 0.002, -0.001), worldFromCameraFromMpeg({2, -1, 0})));
    }
    return views;
}

constexpr double kSmallRadius = 0.03;  // well below the 0.1 m spacing

nlohmann::json reportOf(const fs::path& out) {
    return nlohmann::json::parse(test::readText(out / "report.json"));
}

// A budget below what one view needs: exit status 2, one message naming the budget and the
// amount needed, and no output folder at all, even when an earlier view would fit.
TEST(HardCasesMemory, TooSmallBudgetRefusesAndWritesNothing) {
    std::vector<Camera> views = viewsBesideCameras({0});
    views.push_back(
        makeCamera(cameraSettings(32, 32), "wide", Vec3d(-0.3, 0, 0), worldFromCameraFromMpeg({})));
    const DiskLightField lf(views);
    RaySettings settings;
    settings.blend.window.radius = kSmallRadius;
    const RayRenderer renderer(std::make_shared<const LightField>(loadLightField(lf.inputs)),
                               settings);
    const std::size_t first = renderer.sceneBytesFor(views[0]);
    const std::size_t wide = renderer.sceneBytesFor(views[1]);
    ASSERT_GT(wide, first);
    // 1 KiB fits no view; `first` bytes fit the first view but not the second.
    for (const auto& [budget, needed] :
         {std::pair{std::string("1K"), first}, std::pair{std::to_string(first), wide}}) {
        const fs::path out = lf.dir / ("out" + budget);
        const auto r = runOdibr(
            renderCommand(lf.inputs, lf.views, out, "ray",
                          "--radius " + std::to_string(kSmallRadius) + " --max-memory " + budget));
        EXPECT_EQ(r.exit_code, 2) << r.err;
        EXPECT_NE(r.err.find("--max-memory"), std::string::npos) << r.err;
        EXPECT_NE(r.err.find("needs " + std::to_string(needed) + " bytes"), std::string::npos)
            << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_FALSE(fs::exists(out)) << budget;
    }
}

// A budget that holds any one view's scenes but not all of them: scenes are evicted and
// rebuilt (peak within the budget) and the files are byte-identical to an unlimited render.
TEST(HardCasesMemory, BudgetBelowAllScenesEvictsAndRendersTheSameBytes) {
    std::vector<Camera> views = viewsBesideCameras({0, 4, 8, 0});
    views.back().name = "again";
    const DiskLightField lf(views);
    RaySettings settings;
    settings.blend.window.radius = kSmallRadius;
    const RayRenderer renderer(std::make_shared<const LightField>(loadLightField(lf.inputs)),
                               settings);
    std::size_t largest = 0, total = 0;
    for (std::size_t k = 0; k < 3; ++k) {
        largest = std::max(largest, renderer.sceneBytesFor(views[k]));
        total += renderer.sceneBytesFor(views[k]);
    }
    const std::size_t budget = largest + largest / 2;
    ASSERT_LT(budget, total);

    const std::string radius = "--radius " + std::to_string(kSmallRadius);
    const fs::path unlimited = lf.dir / "unlimited", bounded = lf.dir / "bounded";
    auto r = runOdibr(renderCommand(lf.inputs, lf.views, unlimited, "ray", radius));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = runOdibr(renderCommand(lf.inputs, lf.views, bounded, "ray",
                               radius + " --max-memory " + std::to_string(budget)));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::vector<std::string> names;
    for (const Camera& v : views) names.push_back(v.name);
    EXPECT_TRUE(viewFiles(bounded, names) == viewFiles(unlimited, names));
    const nlohmann::json free_run = reportOf(unlimited)["ray"], tight = reportOf(bounded)["ray"];
    EXPECT_EQ(free_run["scene_builds"].get<std::size_t>(), 3u);
    EXPECT_EQ(tight["scene_builds"].get<std::size_t>(), 4u);  // the first view's again
    EXPECT_LE(tight["scene_bytes_peak"].get<std::size_t>(), budget);
}

}  // namespace
}  // namespace odibr
