// The disk pattern: which input camera's window dominates each pixel's ray.

#include <gtest/gtest.h>

#include "odibr/disk_pattern.h"

namespace odibr {
namespace {

constexpr double kSpacing = 0.1;

// A 3 × 3 grid of cameras in the plane z = 0, 0.1 m apart, all looking along +z; index
// 3·row + column, x growing with the column.
std::vector<Camera> gridRig() {
    std::vector<Camera> rig;
    for (int row = 0; row < 3; ++row) {
        for (int col = 0; col < 3; ++col) {
            Camera c;
            c.name = "c" + std::to_string(3 * row + col);
            c.width = c.height = 32;
            c.fx = c.fy = 32;
            c.cx = c.cy = 16;
            c.C = Vec3d((col - 1) * kSpacing, (row - 1) * kSpacing, 0);
            rig.push_back(c);
        }
    }
    return rig;
}

// A 64 × 64 view at `centre` with the rig's orientation; one pixel spans 1 cm on the rig's
// plane from 1 m away.
Camera view(const Vec3d& centre) {
    Camera v;
    v.name = "view";
    v.width = v.height = 64;
    v.fx = v.fy = 100;
    v.cx = v.cy = 32;
    v.C = centre;
    return v;
}

int at(const std::vector<int>& pattern, int x, int y) {
    return pattern[std::size_t(y) * 64 + x];
}

TEST(DiskPattern, ViewAtAnInputCentreSeesThatCamera) {
    const std::vector<Camera> rig = gridRig();
    const DiskWindow window{Falloff::Gaussian, 0.08};
    for (int k : {0, 4, 5}) {
        const std::vector<int> pattern = dominantCameras(view(rig[k].C), rig, window);
        EXPECT_EQ(at(pattern, 32, 32), k);
        // Every ray through a camera's centre crosses its plane there.
        for (int d : pattern) ASSERT_EQ(d, k);
    }
}

TEST(DiskPattern, DisksSeenFromBehindTheRig) {
    const std::vector<Camera> rig = gridRig();
    const DiskWindow window{Falloff::Linear, 0.03};
    const Camera v = view({0, 0, -1});  // behind camera 4, 1 m from the rig's plane
    const std::vector<int> pattern = dominantCameras(v, rig, window);
    EXPECT_EQ(at(pattern, 32, 32), 4);
    EXPECT_EQ(at(pattern, 42, 32), 5);   // 10.5 cm to the right on the plane
    EXPECT_EQ(at(pattern, 32, 22), 1);   // 9.5 cm up
    EXPECT_EQ(at(pattern, 37, 32), -1);  // 5.5 cm: between two disks of 3 cm
    EXPECT_EQ(at(pattern, 0, 0), -1);

    const Image image = diskPattern(v, rig, window);
    ASSERT_EQ(image.channels, 3);
    for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(image.at(37, 32, c), 0.0f);
        EXPECT_EQ(image.at(32, 32, c), patternColour(4)[c]);
    }
}

TEST(DiskPattern, NoWindowLooksBackAtTheView) {
    const std::vector<Camera> rig = gridRig();
    Camera v = view({0, 0, 1});
    v.R_wc = Eigen::AngleAxisd(kPi, Vec3d::UnitY()).toRotationMatrix();  // looking along −z
    const Image image = diskPattern(v, rig, DiskWindow{Falloff::Gaussian, 10.0});
    for (float value : image.pixels) ASSERT_EQ(value, 0.0f);
}

TEST(DiskPattern, ColoursAreDistinctAndBright) {
    for (int i = 0; i < 200; ++i) {
        const Vec3f a = patternColour(i);
        EXPECT_GE(a.maxCoeff(), 0.69f) << i;
        EXPECT_TRUE(a.minCoeff() >= 0.0f && a.maxCoeff() <= 1.0f) << i;
        for (int j = 0; j < i; ++j) {
            ASSERT_GT((a - patternColour(j)).norm(), 1.0f / 255) << i << " " << j;
        }
    }
}

}  // namespace
}  // namespace odibr
