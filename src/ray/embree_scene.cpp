#include "embree_scene.h"

#include <stdexcept>
#include <string>

namespace odibr {

namespace {

const char* codeName(RTCError code) {
    switch (code) {
        case RTC_ERROR_NONE:
            return "RTC_ERROR_NONE";
        case RTC_ERROR_UNKNOWN:
            return "RTC_ERROR_UNKNOWN";
        case RTC_ERROR_INVALID_ARGUMENT:
            return "RTC_ERROR_INVALID_ARGUMENT";
        case RTC_ERROR_INVALID_OPERATION:
            return "RTC_ERROR_INVALID_OPERATION";
        case RTC_ERROR_OUT_OF_MEMORY:
            return "RTC_ERROR_OUT_OF_MEMORY";
        case RTC_ERROR_UNSUPPORTED_CPU:
            return "RTC_ERROR_UNSUPPORTED_CPU";
        case RTC_ERROR_CANCELLED:
            return "RTC_ERROR_CANCELLED";
    }
    return "unknown Embree error";
}

// Embree keeps one error code per thread and device, and reports the message only to the
// callback, on the failing thread: the message waits here for the check that reads the code.
struct PendingError {
    const void* device = nullptr;
    std::string message;
};
thread_local PendingError t_pending;

}  // namespace

EmbreeDevice::EmbreeDevice() {
    // Points trace faster with 8-wide AVX2 kernels than with the AVX-512 default; Embree
    // falls back to what the CPU offers when AVX2 is missing.
    m_device = rtcNewDevice("isa=avx2");
    if (!m_device) m_device = rtcNewDevice(nullptr);
    if (!m_device) throw std::runtime_error("Embree: cannot create a device");
    rtcSetDeviceErrorFunction(m_device, &EmbreeDevice::error, this);
    rtcSetDeviceMemoryMonitorFunction(m_device, &EmbreeDevice::monitor, this);
}

EmbreeDevice::~EmbreeDevice() {
    // A later device at this address must not inherit an unchecked message.
    if (t_pending.device == this) t_pending = {};
    rtcReleaseDevice(m_device);
}

void EmbreeDevice::check(const char* what) const {
    const RTCError code = rtcGetDeviceError(m_device);
    std::string message;
    if (t_pending.device == this) {
        message = std::move(t_pending.message);
        t_pending = {};
    }
    if (code == RTC_ERROR_NONE) return;
    throw std::runtime_error(std::string("Embree: cannot ") + what + ": " + codeName(code) +
                             (message.empty() ? "" : " (" + message + ")"));
}

void EmbreeDevice::error(void* user, RTCError, const char* message) {
    // The first message since the last check goes with the code Embree keeps, its first too.
    if (t_pending.device != user || t_pending.message.empty()) {
        t_pending = {user, message ? message : ""};
    }
}

bool EmbreeDevice::monitor(void* user, std::ptrdiff_t bytes, bool) {
    static_cast<EmbreeDevice*>(user)->m_bytes.fetch_add(bytes);
    return true;
}

SurfelScene::SurfelScene(const EmbreeDevice& device, SurfelSet surfels)
    : m_surfels(std::move(surfels)) {
    const std::ptrdiff_t before = device.bytesInUse();
    // Owned from creation: a throw below releases the scene, and with it its geometry.
    m_scene.reset(rtcNewScene(device.handle()));
    const GeometryOwner geometry(
        rtcNewGeometry(device.handle(), RTC_GEOMETRY_TYPE_ORIENTED_DISC_POINT));
    device.check("create a surfel scene");
    const std::size_t n = m_surfels.size();
    rtcSetSharedGeometryBuffer(geometry.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4,
                               m_surfels.centres.data(), 0, 4 * sizeof(float), n);
    rtcSetSharedGeometryBuffer(geometry.get(), RTC_BUFFER_TYPE_NORMAL, 0, RTC_FORMAT_FLOAT3,
                               m_surfels.normals.data(), 0, 4 * sizeof(float), n);
    rtcCommitGeometry(geometry.get());
    rtcAttachGeometry(m_scene.get(), geometry.get());
    device.check("set up the surfel geometry");
    rtcCommitScene(m_scene.get());
    device.check("build a surfel scene");
    const std::ptrdiff_t grown = device.bytesInUse() - before;
    m_bvh_bytes = grown > 0 ? std::size_t(grown) : 0;
}

}  // namespace odibr
