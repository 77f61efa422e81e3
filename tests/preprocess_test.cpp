// Edge pre-processing: a pixel coloured like the other side of a depth edge takes the
// background's colour; clean edges stay as they are.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>

#include "odibr/preprocess.h"

namespace odibr {
namespace {

constexpr int kWidth = 16, kHeight = 12, kEdge = 8;  // x < kEdge is the foreground
const float kWhite[3] = {0.85f, 0.8f, 0.75f}, kRed[3] = {0.5f, 0.08f, 0.05f};

// A white near wall on the left, a red far wall on the right, both mildly textured; colour
// and depth agree everywhere.
View cleanEdge() {
    View view;
    view.entry.camera.width = kWidth;
    view.entry.camera.height = kHeight;
    view.color = Image(kWidth, kHeight, 3);
    view.depth = Image(kWidth, kHeight, 1);
    for (int y = 0; y < kHeight; ++y) {
        for (int x = 0; x < kWidth; ++x) {
            const bool front = x < kEdge;
            const float texture = 0.04f * std::sin(1.7f * x + 2.3f * y);
            for (int c = 0; c < 3; ++c) {
                view.color.at(x, y, c) = (front ? kWhite[c] : kRed[c]) + texture;
            }
            view.depth.at(x, y) = front ? 1.0f + 0.01f * y : 3.0f;
        }
    }
    return view;
}

void setMix(View& view, int x, int y, float white_share) {
    for (int c = 0; c < 3; ++c) {
        view.color.at(x, y, c) = white_share * kWhite[c] + (1 - white_share) * kRed[c];
    }
}

// Every pixel but `changed` keeps its colour exactly.
void expectOnlyChanged(const View& before, const View& after, int cx, int cy) {
    for (int y = 0; y < kHeight; ++y) {
        for (int x = 0; x < kWidth; ++x) {
            if (x == cx && y == cy) continue;
            for (int c = 0; c < 3; ++c) {
                ASSERT_EQ(after.color.at(x, y, c), before.color.at(x, y, c)) << x << "," << y;
            }
        }
    }
}

TEST(FixEdges, CleanEdgeIsUntouched) {
    const View before = cleanEdge();
    View view = before;
    const EdgeFixStats stats = fixDepthEdges(view);
    EXPECT_EQ(stats.edge_pixels, std::size_t(2 * kHeight));
    EXPECT_EQ(stats.fixed(), 0u);
    EXPECT_EQ(view.color.pixels, before.color.pixels);
}

// A foreground pixel coloured mostly like the background: it takes the background's colour.
TEST(FixEdges, ForegroundPixelWithBackgroundColour) {
    View before = cleanEdge();
    setMix(before, kEdge - 1, 5, 0.25f);
    View view = before;
    const EdgeFixStats stats = fixDepthEdges(view);
    EXPECT_EQ(stats.foreground_fixed, 1u);
    EXPECT_EQ(stats.background_fixed, 0u);
    for (int c = 0; c < 3; ++c)
        EXPECT_EQ(view.color.at(kEdge - 1, 5, c), before.color.at(kEdge + 1, 5, c));
    expectOnlyChanged(before, view, kEdge - 1, 5);
}

// A background pixel with the foreground's colour (the halo around a disocclusion): it takes
// the colour of the next background pixel.
TEST(FixEdges, BackgroundPixelWithForegroundColour) {
    View before = cleanEdge();
    setMix(before, kEdge, 8, 0.9f);
    View view = before;
    const EdgeFixStats stats = fixDepthEdges(view);
    EXPECT_EQ(stats.foreground_fixed, 0u);
    EXPECT_EQ(stats.background_fixed, 1u);
    for (int c = 0; c < 3; ++c)
        EXPECT_EQ(view.color.at(kEdge, 8, c), before.color.at(kEdge + 1, 8, c));
    expectOnlyChanged(before, view, kEdge, 8);
}

// Pixels without depth are no edge, and the result does not depend on the thread count.
TEST(FixEdges, InvalidDepthIsNoEdgeAndThreadsDoNotMatter) {
    View before = cleanEdge();
    for (int y = 0; y < kHeight; ++y) before.depth.at(kEdge, y) = 0;  // a gap between the walls
    setMix(before, kEdge - 1, 3, 0.0f);
    View one = before, many = before;
    {
        const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        EXPECT_EQ(fixDepthEdges(one).edge_pixels, 0u);
    }
    {
        const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 4);
        (void)fixDepthEdges(many);
    }
    EXPECT_EQ(one.color.pixels, before.color.pixels);
    EXPECT_EQ(many.color.pixels, one.color.pixels);
}

}  // namespace
}  // namespace odibr
