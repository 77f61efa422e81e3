// Ground seen at grazing angles from a planar rig: rows of the distant ground differ in depth by
// more than the 5 % same-surface threshold, yet lie on one plane. The ray renderer must cover
// them as the forward warper does, without a line of holes across the view.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hard_case_support.h"
#include "odibr/image_io.h"
#include "odibr/metrics.h"

namespace odibr {
namespace {

using namespace test;

constexpr double kEyeHeight = 1.5;
constexpr double kGroundEnd = 60;  // where a wall closes the ground

// Textured ground 1.5 m below the rig out to 60 m, a wall there: rows of ground beyond 17 m are
// seen more than 85° from its normal.
SynthScene groundToTheHorizon() {
    SynthScene scene;
    scene.objects.push_back({"ground",
                             Quad{{0.5, 40, -kEyeHeight}, {kGroundEnd - 0.5, 0, 0}, {0, -80, 0}},
                             {noiseTexture({0.7, 0.6, 0.4}, {0.2, 0.3, 0.5}, 8.0), 0}});
    scene.objects.push_back({"wall",
                             Quad{{kGroundEnd, 40, -kEyeHeight}, {0, -80, 0}, {0, 0, 20}},
                             {noiseTexture({0.3, 0.6, 0.7}, {0.8, 0.8, 0.7}, 2.0), 0}});
    return scene;
}

// Per view pixel: 2 where the centre ray meets the ground 85° or more from its normal, 1 where
// it meets the ground less obliquely, 0 elsewhere.
std::vector<std::uint8_t> groundOf(const SynthScene& scene, const Camera& view) {
    std::vector<std::uint8_t> ground(std::size_t(view.width) * view.height, 0);
    for (int y = 0; y < view.height; ++y) {
        for (int x = 0; x < view.width; ++x) {
            const Vec3d d = view.rayDirection({x + 0.5, y + 0.5});
            const auto hit = scene.intersect(view.C, d);
            if (!hit || hit->object->name != "ground") continue;
            ground[std::size_t(y) * view.width + x] =
                std::abs(d.z()) <= std::cos(radians(85)) ? 2 : 1;
        }
    }
    return ground;
}

struct GroundFigures {
    std::size_t grazing = 0, ground_holes = 0, holes = 0;
    double grazing_psnr = 0;  // on the covered grazing ground
};

GroundFigures figuresOf(const Film& film, const Truth& truth,
                        const std::vector<std::uint8_t>& ground) {
    GroundFigures f;
    std::vector<std::uint8_t> excluded(ground.size());
    for (std::size_t p = 0; p < ground.size(); ++p) {
        f.grazing += ground[p] == 2;
        f.ground_holes += ground[p] && film.holes[p];
        f.holes += film.holes[p] && truth.depth.pixels[p] > 0;
        excluded[p] = ground[p] != 2 || film.holes[p];
    }
    f.grazing_psnr = psnr8(srgbEncoded(film.rgb), srgbEncoded(truth.color), excluded);
    return f;
}

struct GroundCase {
    const char* label;
    Vec3d centre;
};

class GrazingGround : public ::testing::TestWithParam<GroundCase> {};

TEST_P(GrazingGround, RayCoversItAsTheWarperDoes) {
    const SynthScene scene = groundToTheHorizon();
    const CameraSettings settings = cameraSettings(96, 64, 40);
    const LightField lf = synthLightField(scene, makeRig(parseRigSpec("plane:5:3:0.1"), settings));
    const Camera view = perspectiveView(settings, GetParam().centre, {0, 0, 0});
    const Truth truth = truthOf(scene, view);
    const std::vector<std::uint8_t> ground = groundOf(scene, view);
    const GroundFigures ray = figuresOf(renderAuto("ray", lf, view), truth, ground);
    const GroundFigures warp = figuresOf(renderAuto("warp", lf, view), truth, ground);
    ASSERT_GE(ray.grazing, std::size_t(view.width) * 8) << "a band of grazing rows";
    // Before the planarity rule the ray renderer left whole rows of ground 13–14 m away as
    // holes here (288 and 99 pixels) where the warper leaves none.
    EXPECT_LE(ray.holes, warp.holes) << GetParam().label;
    EXPECT_EQ(ray.ground_holes, 0u) << GetParam().label;
    // Measured 45.4 and 44.4 dB (45.5 and 44.9 with the edge band at pixel scale; 45.1 and 44.8
    // before the rule; the warper 41.7 and 38.1). The sub-pixel edge band costs the rows next to
    // the far wall 0.5 dB in the second view.
    EXPECT_GE(ray.grazing_psnr, 44.0) << GetParam().label;
    EXPECT_GE(ray.grazing_psnr, warp.grazing_psnr + 2) << GetParam().label;
}

INSTANTIATE_TEST_SUITE_P(Views, GrazingGround,
                         ::testing::Values(GroundCase{"off_camera", {0, 0.15, -0.05}},
                                           GroundCase{"between_cameras", {0, 0.05, 0.05}}),
                         [](const auto& info) { return std::string(info.param.label); });

}  // namespace
}  // namespace odibr
