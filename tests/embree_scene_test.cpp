// The Embree wrapper: Embree's errors become exceptions that carry Embree's own message, and a
// surfel scene whose construction fails leaves nothing behind on the device.

#include "ray/embree_scene.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>

namespace odibr {
namespace {

// n surfels of radius 0.6 on the plane z = 1, one per unit of a 100-wide grid, facing -z.
SurfelSet planeSurfels(std::size_t n) {
    SurfelSet set;
    set.count = n;
    set.centres.assign(4 * n + 4, 0.0f);  // padded as Embree requires
    set.normals.assign(4 * n + 4, 0.0f);
    for (std::size_t i = 0; i < n; ++i) {
        set.centres[4 * i] = float(i % 100);
        set.centres[4 * i + 1] = float(i / 100);
        set.centres[4 * i + 2] = 1.0f;
        set.centres[4 * i + 3] = 0.6f;
        set.normals[4 * i + 2] = -1.0f;
        const auto pixel = std::uint32_t(i);
        std::memcpy(&set.normals[4 * i + 3], &pixel, sizeof pixel);
    }
    return set;
}

// An Embree call that fails: a buffer of more items than Embree can index.
void failAnEmbreeCall(const EmbreeDevice& device) {
    const RTCGeometry geometry =
        rtcNewGeometry(device.handle(), RTC_GEOMETRY_TYPE_ORIENTED_DISC_POINT);
    float point[8] = {};
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, point, 0,
                               4 * sizeof(float), (std::size_t(1) << 32) + 1);
    rtcReleaseGeometry(geometry);
}

std::string messageOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "(nothing thrown)";
}

TEST(EmbreeScene, BuildsAndIntersects) {
    const EmbreeDevice device;
    const SurfelScene scene(device, planeSurfels(1000));
    EXPECT_GT(scene.bytes(), scene.surfels().bytes());  // the BVH is counted
    SurfelScene::Hit hit{};
    ASSERT_TRUE(scene.intersect({3.2f, 4.1f, 0.0f}, {0.0f, 0.0f, 1.0f}, 10.0f, hit));
    EXPECT_FLOAT_EQ(hit.t, 1.0f);
    EXPECT_EQ(hit.surfel, 403u);
    EXPECT_FALSE(scene.intersect({3.2f, 4.1f, 0.0f}, {0.0f, 0.0f, 1.0f}, 0.5f, hit));
    EXPECT_NO_THROW(device.check("trace"));
}

TEST(EmbreeScene, ErrorsThrowWithEmbreeCodeAndMessage) {
    const EmbreeDevice device;
    failAnEmbreeCall(device);
    const std::string message = messageOf([&] { device.check("set a buffer"); });
    EXPECT_NE(message.find("cannot set a buffer"), std::string::npos) << message;
    EXPECT_NE(message.find("RTC_ERROR_INVALID_ARGUMENT"), std::string::npos) << message;
    EXPECT_NE(message.find("buffer too large"), std::string::npos) << message;
    // Checked once, the error is gone.
    EXPECT_NO_THROW(device.check("set a buffer"));
}

// Refuses every allocation Embree asks for, counting none.
bool refuseAllocations(void*, std::ptrdiff_t bytes, bool) {
    return bytes <= 0;
}

TEST(EmbreeScene, AFailedBuildThrowsEmbreeMessage) {
    const EmbreeDevice device;
    rtcSetDeviceMemoryMonitorFunction(device.handle(), &refuseAllocations, nullptr);
    const std::string message =
        messageOf([&] { const SurfelScene scene(device, planeSurfels(10000)); });
    EXPECT_NE(message.find("cannot build a surfel scene"), std::string::npos) << message;
    EXPECT_NE(message.find("RTC_ERROR_OUT_OF_MEMORY"), std::string::npos) << message;
    EXPECT_NE(message.find("memory monitor"), std::string::npos) << message;
}

TEST(EmbreeScene, AFailedConstructionReleasesItsScene) {
    const EmbreeDevice device;
    const std::ptrdiff_t before = device.bytesInUse();
    {
        const SurfelScene scene(device, planeSurfels(10000));
        ASSERT_GT(device.bytesInUse(), before);  // a BVH shows on the device
    }
    ASSERT_EQ(device.bytesInUse(), before);
    // A failed call not checked yet makes the construction throw: whatever the constructor made
    // by then must go.
    failAnEmbreeCall(device);
    EXPECT_THROW(const SurfelScene scene(device, planeSurfels(10000)), std::runtime_error);
    EXPECT_EQ(device.bytesInUse(), before);
    EXPECT_NO_THROW(device.check("build a surfel scene"));
}

}  // namespace
}  // namespace odibr
