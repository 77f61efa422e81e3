#include "embree_scene.h"

#include <string>

#include "odibr/error.h"

namespace odibr {

namespace {

void throwOnDeviceError(RTCDevice device, const char* what) {
    const RTCError code = rtcGetDeviceError(device);
    if (code != RTC_ERROR_NONE) {
        throw std::runtime_error(std::string("Embree failed to ") + what + " (error " +
                                 std::to_string(int(code)) + ")");
    }
}

}  // namespace

EmbreeDevice::EmbreeDevice() {
    // Points trace faster with 8-wide AVX2 kernels than with the AVX-512 default; Embree
    // falls back to what the CPU offers when AVX2 is missing.
    m_device = rtcNewDevice("isa=avx2");
    if (!m_device) m_device = rtcNewDevice(nullptr);
    if (!m_device) throw std::runtime_error("Embree: cannot create a device");
    rtcSetDeviceMemoryMonitorFunction(m_device, &EmbreeDevice::monitor, this);
}

EmbreeDevice::~EmbreeDevice() {
    rtcReleaseDevice(m_device);
}

bool EmbreeDevice::monitor(void* user, std::ptrdiff_t bytes, bool) {
    static_cast<EmbreeDevice*>(user)->m_bytes.fetch_add(bytes);
    return true;
}

SurfelScene::SurfelScene(const EmbreeDevice& device, SurfelSet surfels)
    : m_surfels(std::move(surfels)) {
    const std::ptrdiff_t before = device.bytesInUse();
    m_scene = rtcNewScene(device.handle());
    const RTCGeometry geometry =
        rtcNewGeometry(device.handle(), RTC_GEOMETRY_TYPE_ORIENTED_DISC_POINT);
    const std::size_t n = m_surfels.size();
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                               m_surfels.centres.data(), 0, 4 * sizeof(float), n);
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_NORMAL, 0, RTC_FORMAT_FLOAT3,
                               m_surfels.normals.data(), 0, 4 * sizeof(float), n);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(m_scene, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(m_scene);
    throwOnDeviceError(device.handle(), "build a surfel scene");
    const std::ptrdiff_t grown = device.bytesInUse() - before;
    m_bvh_bytes = grown > 0 ? std::size_t(grown) : 0;
}

SurfelScene::~SurfelScene() {
    if (m_scene) rtcReleaseScene(m_scene);
}

}  // namespace odibr
