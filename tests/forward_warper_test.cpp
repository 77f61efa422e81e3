// The forward warper (warp/forward_warper): the identity warp, the three rounding modes on
// splats whose positions are known exactly, and output that does not depend on the number of
// threads.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <memory>
#include <random>

#include "hard_case_support.h"
#include "odibr/lightfield.h"
#include "warp/forward_warper.h"

namespace odibr {
namespace {

using namespace test;

// One 24 × 20 camera looking at a fronto-parallel plane 2 m away, with random colours and a
// few pixels without depth.
LightField oneCamera() {
    View v;
    v.entry.camera = perspectiveView(cameraSettings(24, 20, 60), {0.3, -0.1, 0.2}, {10, -5, 2});
    v.color = Image(24, 20, 3);
    v.depth = Image(24, 20, 1, 2.0f);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> colour(0.05f, 1.0f);
    for (float& c : v.color.pixels) c = colour(rng);
    for (const int p : {0, 37, 38, 250, 479}) v.depth.pixels[p] = 0, ++v.invalid_depth;
    LightField lf;
    lf.views.push_back(std::move(v));
    return lf;
}

Film warp(const LightField& lf, const Camera& view, Rounding rounding) {
    BlendSettings blend;
    blend.window.radius = 0.1;
    return ForwardWarper(std::make_shared<const LightField>(lf), blend, rounding).render(view);
}

// A camera warped into itself: every pixel lands on its own centre, so nearest rounding gives
// the image back bit for bit, weight 1 (to float rounding: the pinhole path evaluates the
// footprint ratio in float), and holes exactly where depth is missing.
TEST(ForwardWarper, IdentityWarpReproducesTheImageWithNearestRounding) {
    const LightField lf = oneCamera();
    const View& input = lf.views[0];
    const Film film = warp(lf, input.camera(), Rounding::Nearest);
    for (std::size_t p = 0; p < film.holes.size(); ++p) {
        ASSERT_EQ(film.holes[p], input.depth.pixels[p] == 0) << p;
        if (film.holes[p]) continue;
        EXPECT_EQ(film.depth.pixels[p], input.depth.pixels[p]) << p;
        EXPECT_NEAR(film.weight.pixels[p], 1.0f, 1e-6f) << p;
        for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(film.rgb.pixels[3 * p + k], input.color.pixels[3 * p + k]) << p;
        }
    }
}

// The view at the input's centre with its principal point moved by (+0.3, −0.2) px: the centre
// of input pixel (x, y) lands at (x + 0.8, y + 0.3) exactly. Nearest keeps pixel (x, y); four
// spreads it over (x, y − 1), (x + 1, y − 1), (x, y) and (x + 1, y) with the bilinear tent;
// hybrid keeps the nearest where one landed and takes the tent's neighbours only where none
// did (where depth is missing).
TEST(ForwardWarper, RoundingModesSplatWhereTheyShould) {
    const LightField lf = oneCamera();
    const View& input = lf.views[0];
    Camera view = input.camera();
    view.cx += 0.3, view.cy -= 0.2;
    const int w = view.width, h = view.height;
    const auto colour = [&](int x, int y, int k) { return double(input.color.at(x, y, k)); };
    const auto valid = [&](int x, int y) {
        return x >= 0 && y >= 0 && x < w && y < h && input.depth.at(x, y) > 0;
    };
    // The splats that reach output pixel (x, y) under "four": input pixel (x − i, y + j) with
    // tent weight tx[i] · ty[j].
    const double tx[2] = {0.7, 0.3}, ty[2] = {0.8, 0.2};
    const auto tentMean = [&](int x, int y, int k, bool skip_own) {
        double sum = 0, weight = 0;
        for (int i = 0; i < 2; ++i) {
            for (int j = 0; j < 2; ++j) {
                if ((skip_own && i == 0 && j == 0) || !valid(x - i, y + j)) continue;
                sum += tx[i] * ty[j] * colour(x - i, y + j, k);
                weight += tx[i] * ty[j];
            }
        }
        return weight > 0 ? sum / weight : -1.0;
    };
    const Film nearest = warp(lf, view, Rounding::Nearest);
    const Film four = warp(lf, view, Rounding::Four);
    const Film hybrid = warp(lf, view, Rounding::Hybrid);
    std::size_t filled_by_neighbours = 0;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const std::size_t p = std::size_t(y) * w + x;
            const bool own = valid(x, y);
            const bool any = tentMean(x, y, 0, false) >= 0;
            EXPECT_EQ(nearest.holes[p], !own) << x << "," << y;
            EXPECT_EQ(four.holes[p], !any) << x << "," << y;
            EXPECT_EQ(hybrid.holes[p], !any) << x << "," << y;
            filled_by_neighbours += any && !own;
            for (int k = 0; k < 3; ++k) {
                if (own) {
                    EXPECT_NEAR(nearest.rgb.at(x, y, k), colour(x, y, k), 1e-6) << x << "," << y;
                    EXPECT_NEAR(hybrid.rgb.at(x, y, k), colour(x, y, k), 1e-6) << x << "," << y;
                } else if (any) {
                    EXPECT_NEAR(hybrid.rgb.at(x, y, k), tentMean(x, y, k, true), 1e-6)
                        << x << "," << y;
                }
                if (any) {
                    EXPECT_NEAR(four.rgb.at(x, y, k), tentMean(x, y, k, false), 1e-6)
                        << x << "," << y;
                }
            }
        }
    }
    EXPECT_GE(filled_by_neighbours, 4u);
}

// The same bits for 1, 2 and 7 threads, in every rounding mode, on a rig of 9 cameras.
TEST(ForwardWarper, ThreadCountDoesNotChangeABit) {
    const LightField lf = synthLightField(planeAndBall(), frontRig(cameraSettings(32, 32)), 1);
    const Camera view = perspectiveView(cameraSettings(40, 36, 80), {0.03, -0.02, 0.01}, {7, 4, 2});
    const BlendSettings blend = blendFor(lf, {view});
    const auto shared = std::make_shared<const LightField>(lf);
    for (const Rounding rounding : {Rounding::Nearest, Rounding::Four, Rounding::Hybrid}) {
        std::vector<Film> films;
        for (const int threads : {1, 2, 7}) {
            const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
            films.push_back(ForwardWarper(shared, blend, rounding).render(view));
        }
        ASSERT_LT(films[0].holeFraction(), 0.05) << roundingName(rounding);
        for (std::size_t k = 1; k < films.size(); ++k) {
            EXPECT_EQ(films[k].rgb.pixels, films[0].rgb.pixels) << roundingName(rounding);
            EXPECT_EQ(films[k].depth.pixels, films[0].depth.pixels) << roundingName(rounding);
            EXPECT_EQ(films[k].weight.pixels, films[0].weight.pixels) << roundingName(rounding);
            EXPECT_EQ(films[k].holes, films[0].holes) << roundingName(rounding);
        }
    }
}

// A sample budget too small for one pass warps the view in bands of tile rows (here one per row
// of tiles): the same bits as one pass, in every rounding mode.
TEST(ForwardWarper, BandsOfTileRowsGiveTheSameFilmAsOnePass) {
    const LightField lf = synthLightField(planeAndBall(), frontRig(cameraSettings(48, 40)), 1);
    const Camera view =
        perspectiveView(cameraSettings(72, 100, 80), {0.03, -0.02, 0.01}, {7, 4, 2});
    const BlendSettings blend = blendFor(lf, {view});
    const auto shared = std::make_shared<const LightField>(lf);
    for (const Rounding rounding : {Rounding::Nearest, Rounding::Four, Rounding::Hybrid}) {
        const Film whole = ForwardWarper(shared, blend, rounding).render(view);
        const Film banded = ForwardWarper(shared, blend, rounding, 1).render(view);
        ASSERT_LT(whole.holeFraction(), 0.5) << roundingName(rounding);
        EXPECT_EQ(banded.rgb.pixels, whole.rgb.pixels) << roundingName(rounding);
        EXPECT_EQ(banded.depth.pixels, whole.depth.pixels) << roundingName(rounding);
        EXPECT_EQ(banded.weight.pixels, whole.weight.pixels) << roundingName(rounding);
        EXPECT_EQ(banded.holes, whole.holes) << roundingName(rounding);
    }
}

// Far walls (10 km, 20 km and the 1e8 m the loader accepts) warped into a 1 × 1 view and into
// the camera itself, in every rounding mode: the depth comes back as it went in (the fixed-point
// sums hold depths of any valid size).
TEST(ForwardWarper, FarDepthsComeBackUnchanged) {
    for (const float z : {1e4f, 2e4f, 1e8f}) {
        LightField lf = oneCamera();
        View& input = lf.views[0];
        for (float& d : input.depth.pixels) d = d > 0 ? z : 0.0f;
        Camera tiny = input.camera();
        tiny.width = tiny.height = 1;
        tiny.cx = tiny.cy = 0.5;
        tiny.fx = tiny.fy = input.camera().fx / 24;
        for (const Camera& view : {tiny, input.camera()}) {
            for (const Rounding rounding : {Rounding::Nearest, Rounding::Four, Rounding::Hybrid}) {
                const Film film = warp(lf, view, rounding);
                for (std::size_t p = 0; p < film.holes.size(); ++p) {
                    if (film.holes[p]) continue;
                    ASSERT_NEAR(film.depth.pixels[p], z, 1e-6 * z)
                        << z << " m, " << view.width << "² view, " << roundingName(rounding);
                }
                EXPECT_LT(film.holeFraction(), 0.1) << z << " m, " << roundingName(rounding);
            }
        }
    }
}

// A view 10 cm in front of the wall, looking along it: the wall's points in one input column lie
// 1e-12 m in front of its image plane and project far outside the image (beyond any int): they
// are skipped, and the film holds only sane numbers.
TEST(ForwardWarper, PointsJustInFrontOfTheViewsImagePlaneAreSkipped) {
    const LightField lf = oneCamera();
    const Camera& in = lf.views[0].camera();
    const Vec3d on_wall = in.unprojectCamera({12.5, 10.5}, 2.0);
    Camera view = in;
    view.R_wc.col(2) = in.R_wc.col(0);  // along the wall
    view.R_wc.col(0) = -in.R_wc.col(2);
    view.C = in.toWorld(on_wall + Vec3d(-1e-12, 0.01, -0.1));
    BlendSettings blend;
    blend.window.radius = 30.0;  // wide: the lines through the wall meet the disk plane far out
    const auto shared = std::make_shared<const LightField>(lf);
    for (const Rounding rounding : {Rounding::Nearest, Rounding::Four, Rounding::Hybrid}) {
        const Film film = ForwardWarper(shared, blend, rounding).render(view);
        EXPECT_TRUE(filmIsSane(film)) << roundingName(rounding);
        EXPECT_LT(film.holeFraction(), 1.0) << "the farther columns land in the view";
    }
}

}  // namespace
}  // namespace odibr
