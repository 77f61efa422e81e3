#pragma once
// Per-camera surfel scenes, built on first use and kept under a memory budget: when a view
// needs scenes that do not fit, the least recently used others are released first.

#include <chrono>
#include <cstddef>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "embree_scene.h"
#include "odibr/lightfield.h"

namespace odibr {

// Conservative size of a view's surfel scene before it is built (surfels, per-pixel maps, BVH).
[[nodiscard]] std::size_t estimatedSceneBytes(const View& view);

class SceneCache {
  public:
    SceneCache(const LightField& light_field, const Vec3d& origin, SurfelSettings settings,
               std::size_t budget_bytes);

    // The scenes of `cameras` (indices into the light field), in that order. Throws
    // odibr::Error when they cannot fit in the budget together.
    [[nodiscard]] std::vector<std::shared_ptr<const SurfelScene>> acquire(
        const std::vector<int>& cameras);

    // Whether the scenes of `cameras` fit in the budget together.
    [[nodiscard]] bool fits(const std::vector<int>& cameras) const;

    // Bytes the scenes of `cameras` take together: built ones as built, the others estimated.
    [[nodiscard]] std::size_t bytesNeeded(const std::vector<int>& cameras) const;

    // Throws odibr::Error, naming the bytes needed, when the scenes of `cameras` cannot fit in
    // the budget together; `who` says what needs them (e.g. "view 'v1'").
    void requireFits(const std::vector<int>& cameras, const std::string& who) const;

    // Conservative size of a camera's scene before it is built (surfels and BVH).
    [[nodiscard]] std::size_t estimateBytes(int camera) const;

    struct Stats {
        std::size_t builds = 0;
        std::size_t evictions = 0;
        std::size_t surfels = 0;      // in the scenes built so far
        std::size_t bytes_built = 0;  // their total size
        std::size_t bytes_resident = 0;
        std::size_t bytes_peak = 0;
        double build_seconds = 0;
    };
    [[nodiscard]] Stats stats() const;

  private:
    void evictFor(std::size_t needed, const std::vector<int>& keep);
    [[nodiscard]] std::size_t bytesNeededLocked(const std::vector<int>& cameras) const;
    void requireFitsLocked(const std::vector<int>& cameras, const std::string& who) const;

    const LightField& m_light_field;
    Vec3d m_origin;
    SurfelSettings m_settings;
    std::size_t m_budget;
    EmbreeDevice m_device;
    std::vector<std::shared_ptr<const SurfelScene>> m_scenes;  // by camera, null when absent
    std::vector<std::size_t> m_estimates;                      // estimatedSceneBytes per camera
    std::list<int> m_recent;                                   // most recently used first
    Stats m_stats;
    mutable std::mutex m_mutex;
};

}  // namespace odibr
