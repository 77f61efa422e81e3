// Depth-guided push-pull: every hole is filled, and disocclusions take the background.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "odibr/error.h"
#include "odibr/inpaint.h"

namespace odibr {
namespace {

constexpr int kWidth = 96, kHeight = 64;
constexpr float kNear = 1.0f;
const float kForeground[3] = {0.9f, 0.1f, 0.05f};

// A far plane, slightly slanted, with a smooth texture.
float backgroundDepth(int x, int y) {
    return 4.0f + 0.004f * x + 0.002f * y;
}
void backgroundColour(int x, int y, float* rgb) {
    rgb[0] = 0.15f + 0.1f * std::sin(x * 0.15f);
    rgb[1] = 0.35f + 0.1f * std::cos(y * 0.2f);
    rgb[2] = 0.6f + 0.05f * std::sin((x + y) * 0.1f);
}

bool inSquare(int x, int y) {
    return x >= 30 && x < 54 && y >= 20 && y < 44;
}
// The disocclusion: a strip beside the square's right edge, as a view moved to the right
// sees it.
bool inHole(int x, int y) {
    return x >= 54 && x < 64 && y >= 16 && y < 48;
}

Film squareBeforePlane() {
    Film film(kWidth, kHeight);
    for (int y = 0; y < kHeight; ++y) {
        for (int x = 0; x < kWidth; ++x) {
            const std::size_t p = std::size_t(y) * kWidth + x;
            if (inHole(x, y)) {
                film.holes[p] = 1;
                continue;
            }
            float rgb[3];
            backgroundColour(x, y, rgb);
            const bool front = inSquare(x, y);
            for (int c = 0; c < 3; ++c) film.rgb.at(x, y, c) = front ? kForeground[c] : rgb[c];
            film.depth.at(x, y) = front ? kNear : backgroundDepth(x, y);
            film.weight.at(x, y) = 1;
        }
    }
    return film;
}

struct FillError {
    double worst_colour = 0, mean_colour = 0, worst_depth = 0;  // depth relative
};

// How far the filled hole is from the background behind it.
FillError fillError(const Film& film) {
    FillError e;
    int count = 0;
    for (int y = 0; y < kHeight; ++y) {
        for (int x = 0; x < kWidth; ++x) {
            if (!inHole(x, y)) continue;
            float truth[3];
            backgroundColour(x, y, truth);
            double error = 0;
            for (int c = 0; c < 3; ++c)
                error = std::max(error, double(std::abs(film.rgb.at(x, y, c) - truth[c])));
            e.worst_colour = std::max(e.worst_colour, error);
            e.mean_colour += error;
            ++count;
            const double z = backgroundDepth(x, y);
            e.worst_depth = std::max(e.worst_depth, std::abs(film.depth.at(x, y) - z) / z);
        }
    }
    e.mean_colour /= count;
    return e;
}

TEST(Inpaint, DisocclusionBesideForegroundTakesTheBackground) {
    const Film rendered = squareBeforePlane();
    Film film = rendered;
    EXPECT_EQ(fillHoles(film), std::size_t(10 * 32));
    const FillError e = fillError(film);
    // The foreground is ≥ 0.55 away (red); the texture varies by ±0.1 over ≈ 15 pixels, which
    // a push-pull smooths across a hole 10 pixels wide: a smooth fill misses the texture by
    // ≈ 0.065 on average in its worst channel.
    EXPECT_LT(e.worst_colour, 0.15);
    EXPECT_LT(e.mean_colour, 0.08);
    EXPECT_LT(e.worst_depth, 0.02);
    // Only hole pixels change, and the mask still says which pixels were filled.
    EXPECT_EQ(film.holes, rendered.holes);
    EXPECT_EQ(film.weight.pixels, rendered.weight.pixels);
    for (std::size_t p = 0; p < film.holes.size(); ++p) {
        if (film.holes[p]) continue;
        ASSERT_EQ(film.depth.pixels[p], rendered.depth.pixels[p]);
        for (int c = 0; c < 3; ++c)
            ASSERT_EQ(film.rgb.pixels[3 * p + c], rendered.rgb.pixels[3 * p + c]);
    }
}

// Without the depth preference (every depth within tolerance) the same push-pull lets the
// foreground into the hole: the test above would see it.
TEST(Inpaint, PlainPushPullBleedsForeground) {
    Film film = squareBeforePlane();
    InpaintSettings any_depth;
    any_depth.depth_tolerance = 1e9f;
    (void)fillHoles(film, any_depth);
    const FillError e = fillError(film);
    EXPECT_GT(e.worst_colour, 0.3);
    EXPECT_GT(e.worst_depth, 0.3);
}

TEST(Inpaint, FillsEveryHoleOfAnyShape) {
    Film film = squareBeforePlane();
    std::mt19937 random(7);
    std::bernoulli_distribution drop(0.4);
    for (std::size_t p = 0; p < film.holes.size(); ++p) {
        if (drop(random)) film.holes[p] = 1;
    }
    for (int y = 0; y < kHeight; ++y) {  // a corner and a whole edge of the image too
        for (int x = 0; x < kWidth; ++x) {
            if ((x < 20 && y < 20) || y == kHeight - 1) film.holes[std::size_t(y) * kWidth + x] = 1;
        }
    }
    std::size_t holes = 0;
    for (std::size_t p = 0; p < film.holes.size(); ++p) {
        if (!film.holes[p]) continue;
        ++holes;
        film.depth.pixels[p] = 0;
        for (int c = 0; c < 3; ++c) film.rgb.pixels[3 * p + c] = 0;
    }
    EXPECT_EQ(fillHoles(film), holes);
    for (std::size_t p = 0; p < film.holes.size(); ++p) {
        const float z = film.depth.pixels[p];
        ASSERT_TRUE(z >= kNear && z <= backgroundDepth(kWidth, kHeight)) << p;
        for (int c = 0; c < 3; ++c) ASSERT_TRUE(std::isfinite(film.rgb.pixels[3 * p + c]));
    }
}

TEST(Inpaint, NothingToFillFrom) {
    Film film(8, 4);
    std::fill(film.holes.begin(), film.holes.end(), 1);
    EXPECT_EQ(fillHoles(film), 0u);
    for (float z : film.depth.pixels) EXPECT_EQ(z, 0.0f);
    Film empty;
    EXPECT_EQ(fillHoles(empty), 0u);
}

TEST(Inpaint, KnowsItsNames) {
    EXPECT_EQ(inpaintFromName("depth"), Inpaint::Depth);
    EXPECT_EQ(inpaintFromName("none"), Inpaint::None);
    EXPECT_FALSE(inpaintFromName("telea").has_value());
    EXPECT_STREQ(inpaintName(Inpaint::Depth), "depth");
}

}  // namespace
}  // namespace odibr
