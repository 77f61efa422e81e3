// Depth codecs: MPEG normalized inverse depth and linear quantization, invalid samples, and the
// 16-bit PNG depth of the shared dataset against its float EXR.

#include "odibr/depth_codec.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "odibr/camera_json.h"
#include "odibr/error.h"
#include "odibr/image.h"
#include "odibr/image_io.h"
#include "odibr/lightfield.h"
#include "test_support.h"

namespace odibr {
namespace {

namespace fs = std::filesystem;
using Q = DepthQuantization;

double maxLevel(int bits) {
    return double((std::uint64_t(1) << bits) - 1);
}

TEST(DepthCodec, EveryLevelRoundTrips) {
    for (const Q q : {Q::Inverse, Q::Linear}) {
        for (const int bits : {1, 8, 10, 16}) {
            for (std::uint32_t level = 0; level <= std::uint32_t(maxLevel(bits)); ++level) {
                const double z = dequantizeDepth(level, bits, 0.5, 10.0, q);
                ASSERT_EQ(quantizeDepth(z, bits, 0.5, 10.0, q), level) << bits << " bits";
            }
        }
    }
}

TEST(DepthCodec, EndLevelsAreNearAndFar) {
    // Inverse depth: the highest level is the nearest depth; linear: the lowest.
    EXPECT_DOUBLE_EQ(dequantizeDepth(65535, 16, 0.1, 1000.0, Q::Inverse), 0.1);
    EXPECT_DOUBLE_EQ(dequantizeDepth(0, 16, 0.1, 1000.0, Q::Inverse), 1000.0);
    EXPECT_DOUBLE_EQ(dequantizeDepth(0, 16, 0.1, 1000.0, Q::Linear), 0.1);
    EXPECT_DOUBLE_EQ(dequantizeDepth(65535, 16, 0.1, 1000.0, Q::Linear), 1000.0);
}

// Quantizing and decoding again moves a depth by at most half a step: a step of inverse depth
// (1/near − 1/far) / (2^bits − 1) or of depth (far − near) / (2^bits − 1).
TEST(DepthCodec, ErrorWithinHalfAStep) {
    const double near = 0.1, far = 1000.0;
    for (const int bits : {8, 10, 16}) {
        const double inverse_step = (1 / near - 1 / far) / maxLevel(bits);
        const double linear_step = (far - near) / maxLevel(bits);
        for (int i = 0; i <= 10000; ++i) {
            const double z = near * std::pow(far / near, i / 10000.0);  // log-uniform
            const double zi = dequantizeDepth(quantizeDepth(z, bits, near, far, Q::Inverse), bits,
                                              near, far, Q::Inverse);
            ASSERT_LE(std::abs(1 / zi - 1 / z), 0.5 * inverse_step * (1 + 1e-9)) << z;
            const double zl = dequantizeDepth(quantizeDepth(z, bits, near, far, Q::Linear), bits,
                                              near, far, Q::Linear);
            ASSERT_LE(std::abs(zl - z), 0.5 * linear_step * (1 + 1e-9)) << z;
        }
    }
}

TEST(DepthCodec, DepthsOutsideTheRangeClamp) {
    EXPECT_EQ(quantizeDepth(0.01, 16, 0.5, 10.0, Q::Inverse), 65535u);
    EXPECT_EQ(quantizeDepth(100.0, 16, 0.5, 10.0, Q::Inverse), 0u);
    EXPECT_EQ(quantizeDepth(0.01, 16, 0.5, 10.0, Q::Linear), 0u);
    EXPECT_EQ(quantizeDepth(100.0, 16, 0.5, 10.0, Q::Linear), 65535u);
}

TEST(DepthCodec, ValidDepth) {
    EXPECT_TRUE(isValidDepth(1.0f));
    EXPECT_TRUE(isValidDepth(kMinValidDepth));
    EXPECT_TRUE(isValidDepth(kMaxValidDepth));
    for (const float z :
         {0.0f, -1.0f, 1e9f, std::numeric_limits<float>::quiet_NaN(),
          std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()}) {
        EXPECT_FALSE(isValidDepth(z)) << z;
    }
}

CameraEntry smallCamera(int width, int height) {
    CameraEntry entry;
    entry.camera.name = "c";
    entry.camera.width = width;
    entry.camera.height = height;
    entry.camera.fx = entry.camera.fy = 4;
    entry.camera.cx = width / 2.0;
    entry.camera.cy = height / 2.0;
    entry.camera.depth_near = 0.5;
    entry.camera.depth_far = 10.0;
    return entry;
}

// A 16-bit PNG holding exactly these levels, one row.
fs::path writeLevels(const test::ScratchDir& dir, const std::vector<std::uint32_t>& levels) {
    Image image(int(levels.size()), 1, 1);
    for (std::size_t i = 0; i < levels.size(); ++i) image.pixels[i] = float(levels[i] / 65535.0);
    const fs::path file = dir / "depth16.png";
    writeImageFile(file, image, SampleType::Uint16);
    return file;
}

TEST(DepthCodec, LevelZeroIsInvalidOnlyWithHasInvalidDepth) {
    const test::ScratchDir dir("depth-codec");
    const std::vector<std::uint32_t> levels = {0, 1, 30000, 0, 65535};
    const fs::path file = writeLevels(dir, levels);
    CameraEntry entry = smallCamera(int(levels.size()), 1);

    entry.has_invalid_depth = true;
    std::size_t invalid = 99;
    Image depth = loadDepth(file, entry, invalid);
    EXPECT_EQ(invalid, 2u);
    for (std::size_t i = 0; i < levels.size(); ++i) {
        const double expected =
            levels[i] == 0 ? 0.0 : dequantizeDepth(levels[i], 16, 0.5, 10.0, Q::Inverse);
        EXPECT_NEAR(depth.pixels[i], expected, 1e-6 * expected) << i;
    }

    entry.has_invalid_depth = false;  // level 0 is then the far plane
    depth = loadDepth(file, entry, invalid);
    EXPECT_EQ(invalid, 0u);
    EXPECT_FLOAT_EQ(depth.pixels[0], 10.0f);
    EXPECT_FLOAT_EQ(depth.pixels[4], 0.5f);
}

TEST(DepthCodec, LinearQuantizationIsReadOnRequest) {
    const test::ScratchDir dir("depth-codec");
    const fs::path file = writeLevels(dir, {0, 32768, 65535});
    CameraEntry entry = smallCamera(3, 1);
    entry.depth_quantization = Q::Linear;
    std::size_t invalid = 0;
    const Image depth = loadDepth(file, entry, invalid);
    EXPECT_FLOAT_EQ(depth.pixels[0], 0.5f);
    EXPECT_NEAR(depth.pixels[1], 0.5 + 9.5 * 32768 / 65535.0, 1e-5);
    EXPECT_FLOAT_EQ(depth.pixels[2], 10.0f);
}

TEST(DepthCodec, NonFiniteFloatDepthIsInvalid) {
    const test::ScratchDir dir("depth-codec");
    const float inf = std::numeric_limits<float>::infinity();
    const std::vector<float> values = {2.0f, std::nanf(""), inf, -inf, -1.0f, 0.0f, 1e9f, 3.0f};
    Image image(int(values.size()), 1, 1);
    image.pixels = values;
    const fs::path file = dir / "depth.exr";
    writeImageFile(file, image, SampleType::Float);
    std::size_t invalid = 0;
    const Image depth = loadDepth(file, smallCamera(int(values.size()), 1), invalid);
    EXPECT_EQ(invalid, 6u);
    const std::vector<float> expected = {2.0f, 0, 0, 0, 0, 0, 0, 3.0f};
    EXPECT_EQ(depth.pixels, expected);
}

// The dataset's 16-bit inverse depth is its float EXR quantized: decoded, each pixel lies within
// half a quantization step of the EXR (in inverse depth, the quantity that was quantized).
TEST(DepthCodec, SharedPngDepthMatchesExr) {
    ODIBR_REQUIRE_SHARED(dir, "classroom_ico42_256");
    const CameraList list = readCameraList(dir / "cameras.json");
    std::size_t checked = 0;
    double worst_steps = 0, tolerance = 0.5;
    for (std::size_t i = 0; i < list.cameras.size(); i += 5) {
        CameraEntry png = list.cameras[i];
        CameraEntry exr = png;
        png.depth_file = png.camera.name + "_depth16.png";
        exr.depth_file = exr.camera.name + "_depth.exr";
        std::size_t invalid_png = 0, invalid_exr = 0;
        const Image zq = loadDepth(dir / png.depth_file, png, invalid_png);
        const Image z = loadDepth(dir / exr.depth_file, exr, invalid_exr);
        EXPECT_EQ(invalid_png, invalid_exr) << png.camera.name;
        const double near = png.camera.depth_near, far = png.camera.depth_far;
        const double step = (1 / near - 1 / far) / maxLevel(png.bit_depth_depth);
        // Half a step, plus the float32 rounding of both decoded depths (worst at near).
        tolerance = std::max(tolerance, 0.5 + 2 * std::ldexp(1.0, -24) * (1 / near) / step);
        for (std::size_t p = 0; p < z.pixels.size(); ++p) {
            if (z.pixels[p] == 0) continue;
            // Depths beyond the declared range are stored as its end.
            const double clamped = std::clamp(double(z.pixels[p]), near, far);
            const double steps = std::abs(1 / double(zq.pixels[p]) - 1 / clamped) / step;
            worst_steps = std::max(worst_steps, steps);
            ++checked;
        }
    }
    EXPECT_GT(checked, 9u * 256 * 256 / 2);
    EXPECT_LE(worst_steps, tolerance);
    RecordProperty("worst_error_in_steps", std::to_string(worst_steps));
}

// An EXR header attribute that declares more bytes than the file holds is refused before
// OpenEXR allocates them (a 40-byte file once made it allocate 1.7 GB).
TEST(DepthCodec, ExrAttributeBeyondTheFileIsRefusedUpFront) {
    const test::ScratchDir dir("depth-codec-exr");
    const fs::path file = dir / "huge_attribute.exr";
    std::string bytes("\x76\x2f\x31\x01\x02\x00\x00\x00", 8);
    bytes += std::string("comments\0string\0", 16);
    bytes += std::string("\xff\xff\xff\x3f", 4);  // 1 GiB of string value
    bytes += "abc";
    test::writeText(file, bytes);
    try {
        (void)readImageFile(file, "depth");
        FAIL() << "read";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("corrupt EXR (attribute comments declares"),
                  std::string::npos)
            << e.what();
        EXPECT_EQ(e.file(), file.string());
    }
}

// Where a depth map declares invalid depth, code 0 stands for "no depth": a valid depth that
// would quantise to it (at or beyond the far plane; at or before the near plane, linearly) takes
// code 1, every other depth its own code; without the declaration code 0 is depth like any other.
TEST(DepthCodec, ValidDepthNeverTakesTheInvalidCode) {
    using Q = DepthQuantization;
    const double near = 0.5, far = 10.0;
    for (const Q q : {Q::Inverse, Q::Linear}) {
        for (const int bits : {8, 10, 16}) {
            for (const float z : {0.25f, 0.5f, 0.7f, 3.0f, 9.99f, 10.0f, 20.0f, 1e8f}) {
                const std::uint32_t plain = quantizeDepth(z, bits, near, far, q);
                EXPECT_EQ(depthCode(z, bits, near, far, q, false), plain) << z;
                EXPECT_EQ(depthCode(z, bits, near, far, q, true), std::max(plain, 1u)) << z;
            }
            for (const float invalid : {0.0f, -1.0f, std::numeric_limits<float>::quiet_NaN()}) {
                EXPECT_EQ(depthCode(invalid, bits, near, far, q, true), 0u);
                EXPECT_EQ(depthCode(invalid, bits, near, far, q, false), 0u);
            }
        }
    }
}

}  // namespace
}  // namespace odibr
