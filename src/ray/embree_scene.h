#pragma once
// The only place the library talks to Embree: an RAII device that turns Embree's errors into
// exceptions, and one scene of oriented-disc points per input view whose buffers are shared
// with (not copied from) its SurfelSet.

#include <embree3/rtcore.h>

#include <atomic>
#include <cstddef>
#include <memory>

#include "ray/surfels.h"

namespace odibr {

class EmbreeDevice {
  public:
    EmbreeDevice();
    ~EmbreeDevice();
    EmbreeDevice(const EmbreeDevice&) = delete;
    EmbreeDevice& operator=(const EmbreeDevice&) = delete;

    [[nodiscard]] RTCDevice handle() const { return m_device; }
    // Bytes Embree holds right now on this device (BVHs and its own buffers).
    [[nodiscard]] std::ptrdiff_t bytesInUse() const { return m_bytes.load(); }

    // Throws std::runtime_error, naming `what` and Embree's error code and message, when an
    // Embree call of this thread on this device has failed since the last check; Embree itself
    // only stores the code until someone asks. Clears the error.
    void check(const char* what) const;

  private:
    static void error(void* user, RTCError code, const char* message);
    static bool monitor(void* user, std::ptrdiff_t bytes, bool post);
    RTCDevice m_device = nullptr;
    std::atomic<std::ptrdiff_t> m_bytes{0};
};

struct SceneRelease {
    void operator()(RTCScene scene) const { rtcReleaseScene(scene); }
};
struct GeometryRelease {
    void operator()(RTCGeometry geometry) const { rtcReleaseGeometry(geometry); }
};
using SceneOwner = std::unique_ptr<RTCSceneTy, SceneRelease>;
using GeometryOwner = std::unique_ptr<RTCGeometryTy, GeometryRelease>;

class SurfelScene {
  public:
    // Throws std::runtime_error when Embree fails; what it made so far is released.
    SurfelScene(const EmbreeDevice& device, SurfelSet surfels);
    SurfelScene(const SurfelScene&) = delete;
    SurfelScene& operator=(const SurfelScene&) = delete;

    [[nodiscard]] RTCScene handle() const { return m_scene.get(); }
    [[nodiscard]] const SurfelSet& surfels() const { return m_surfels; }
    // Surfel buffers plus the BVH Embree built for them.
    [[nodiscard]] std::size_t bytes() const { return m_surfels.bytes() + m_bvh_bytes; }

    struct Hit {
        float t;
        unsigned surfel;
    };
    // First surfel along org + t·dir for t in [0, t_far); false when there is none.
    [[nodiscard]] bool intersect(const Vec3f& org, const Vec3f& dir, float t_far, Hit& hit) const {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        RTCRayHit rh;
        rh.ray.org_x = org.x(), rh.ray.org_y = org.y(), rh.ray.org_z = org.z();
        rh.ray.dir_x = dir.x(), rh.ray.dir_y = dir.y(), rh.ray.dir_z = dir.z();
        rh.ray.tnear = 0.0f;
        rh.ray.tfar = t_far;
        rh.ray.mask = 0xFFFFFFFFu;
        rh.ray.flags = 0;
        rh.ray.time = 0.0f;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(m_scene.get(), &context, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
        hit = {rh.ray.tfar, rh.hit.primID};
        return true;
    }

  private:
    SurfelSet m_surfels;
    SceneOwner m_scene;  // after m_surfels: released before the buffers it shares
    std::size_t m_bvh_bytes = 0;
};

}  // namespace odibr
