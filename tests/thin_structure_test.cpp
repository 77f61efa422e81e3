// Thin structures in the ray renderer: in the centre views of the synthetic "thin" scene, no
// rod of 1 px or more disappears or loses much of its area.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "odibr/lightfield.h"
#include "odibr/rig.h"
#include "odibr/synth.h"
#include "rod_coverage.h"
#include "test_support.h"

namespace odibr {
namespace {

using namespace test;

// The rod widths the scene is built for: 256 px views with a 100° field of view.
CameraSettings thinViewSettings() {
    CameraSettings s;
    s.width = s.height = 256;
    s.fov_deg = 100;
    return s;
}

// Applied per rod and view, to coverage (the rod's area in pixels, see rod_coverage.h): a rod
// whose truth coverage is at least 1 px per pixel of its length (RodCoverage::widthPx) must
// render with coverage above 0 and within 20 % of the truth's, above or below. Thinner rods are
// printed but not judged.
constexpr double kJudgedWidthPx = 1.0;
constexpr double kCoverageTolerance = 0.2;

TEST(ThinStructures, RodsOfAPixelOrMoreKeepTheirCoverageInTheRayRenderer) {
    const SynthScene scene = makeScene("thin");
    const CameraSettings settings = thinViewSettings();
    const std::vector<Camera> rig = makeRig(parseRigSpec("icosphere:2:0.4"), settings);
    const int samples = 2;
    const ScratchDir dir("thin");
    // Written and read back: colour through 8-bit sRGB, as `odibr synth` and `render` see it.
    writeSyntheticLightField(scene, rig, gtViews("centre", rig, settings), samples, dir.path());
    const LightField lf = loadLightField(dir.path());
    const LightField gt = loadLightField(dir / "gt");
    const auto renderer = rendererFor("ray", lf, BlendSettings{}, gt.cameras());

    double thinnest = 1e9, widest = 0;
    for (const View& view : gt.views) {
        const std::string& name = view.camera().name;
        const Film film = renderer->render(view.camera());
        const auto rods = rodCoverage(scene, view.camera(), samples, view.color, film.rgb);
        int judged = 0;
        std::printf("%s: rod, width (px), true and rendered coverage (px), their ratio\n",
                    name.c_str());
        for (const RodCoverage& rod : rods) {
            thinnest = std::min(thinnest, rod.widthPx());
            widest = std::max(widest, rod.widthPx());
            const double ratio = rod.rendered / rod.truth;
            const bool judge = rod.widthPx() >= kJudgedWidthPx;
            const bool within = std::abs(ratio - 1) <= kCoverageTolerance;
            std::printf("  %-26s %5.2f %8.1f %8.1f %6.3f%s\n", rod.name.c_str(), rod.widthPx(),
                        rod.truth, rod.rendered, ratio, judge ? "" : "  (thinner than 1 px)");
            if (!judge) continue;
            ++judged;
            EXPECT_GT(rod.rendered, 0) << name << ": " << rod.name;
            EXPECT_TRUE(within) << name << ": " << rod.name << ", " << rod.widthPx()
                                << " px wide, true coverage " << rod.truth << " px, rendered "
                                << rod.rendered << " px";
        }
        EXPECT_GE(judged, 4) << name << " has few rods to judge";
    }
    // The scene spans the widths it is made for.
    EXPECT_LE(thinnest, 0.6);
    EXPECT_GE(widest, 3.0);
}

}  // namespace
}  // namespace odibr
