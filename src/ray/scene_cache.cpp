#include "scene_cache.h"

#include <algorithm>
#include <cstdio>
#include <numeric>

#include "odibr/error.h"
#include "odibr/interrupt.h"

namespace odibr {

namespace {

// Per surfel 32 B of surfel buffers and, measured, 22-30 B of BVH; per pixel of the image its
// flags and its map to its surfel, 5 B, whether it has depth or not.
constexpr std::size_t kBytesPerSurfelEstimate = 64;
constexpr std::size_t kBytesPerPixel = 5;

// "1.0 KiB", "68.0 KiB", "3.2 MiB", "1.50 GiB".
std::string sizeText(std::size_t bytes) {
    char text[32];
    const double b = double(bytes);
    if (b < 1024.0 * 1024) {
        std::snprintf(text, sizeof text, "%.1f KiB", b / 1024);
    } else if (b < 1024.0 * 1024 * 1024) {
        std::snprintf(text, sizeof text, "%.1f MiB", b / (1024.0 * 1024));
    } else {
        std::snprintf(text, sizeof text, "%.2f GiB", b / (1024.0 * 1024 * 1024));
    }
    return text;
}

}  // namespace

SceneCache::SceneCache(const LightField& light_field, const Vec3d& origin, SurfelSettings settings,
                       std::size_t budget_bytes)
    : m_light_field(light_field),
      m_origin(origin),
      m_settings(settings),
      m_budget(budget_bytes),
      m_scenes(light_field.views.size()),
      m_estimates(light_field.views.size()) {
    for (std::size_t i = 0; i < light_field.views.size(); ++i) {
        m_estimates[i] = estimatedSceneBytes(light_field.views[i]);
    }
}

std::size_t estimatedSceneBytes(const View& view) {
    const std::size_t pixels = view.depth.pixelCount();
    return (pixels - view.invalid_depth) * kBytesPerSurfelEstimate + pixels * kBytesPerPixel + 4096;
}

std::size_t SceneCache::estimateBytes(int camera) const {
    return m_estimates[camera];
}

std::size_t SceneCache::bytesNeededLocked(const std::vector<int>& cameras) const {
    std::size_t total = 0;
    for (int c : cameras) total += m_scenes[c] ? m_scenes[c]->bytes() : estimateBytes(c);
    return total;
}

bool SceneCache::fits(const std::vector<int>& cameras) const {
    const std::lock_guard<std::mutex> lock(m_mutex);
    return bytesNeededLocked(cameras) <= m_budget;
}

std::size_t SceneCache::bytesNeeded(const std::vector<int>& cameras) const {
    const std::lock_guard<std::mutex> lock(m_mutex);
    return bytesNeededLocked(cameras);
}

void SceneCache::requireFits(const std::vector<int>& cameras, const std::string& who) const {
    const std::lock_guard<std::mutex> lock(m_mutex);
    requireFitsLocked(cameras, who);
}

void SceneCache::requireFitsLocked(const std::vector<int>& cameras, const std::string& who) const {
    const std::size_t needed = bytesNeededLocked(cameras);
    if (needed <= m_budget) return;
    throw Error("", "max_memory_bytes", sizeText(m_budget),
                who + " needs " + std::to_string(needed) + " bytes (" + sizeText(needed) +
                    ") for the surfel scenes of " + std::to_string(cameras.size()) +
                    (cameras.size() == 1 ? " camera" : " cameras") +
                    "; raise the memory budget or use fewer inputs");
}

void SceneCache::evictFor(std::size_t needed, const std::vector<int>& keep) {
    // Oldest first, never a scene the current request needs.
    for (auto it = m_recent.end();
         it != m_recent.begin() && m_stats.bytes_resident + needed > m_budget;) {
        --it;
        const int camera = *it;
        if (std::find(keep.begin(), keep.end(), camera) != keep.end()) continue;
        m_stats.bytes_resident -= m_scenes[camera]->bytes();
        m_scenes[camera].reset();
        it = m_recent.erase(it);
        ++m_stats.evictions;
    }
}

std::vector<std::shared_ptr<const SurfelScene>> SceneCache::acquire(
    const std::vector<int>& cameras) {
    const std::lock_guard<std::mutex> lock(m_mutex);
    requireFitsLocked(cameras, "a view");
    std::size_t missing = 0;
    for (int c : cameras) missing += m_scenes[c] ? 0 : estimateBytes(c);
    evictFor(missing, cameras);

    std::vector<std::shared_ptr<const SurfelScene>> out;
    out.reserve(cameras.size());
    for (int c : cameras) {
        if (!m_scenes[c]) {
            throwIfInterrupted();
            const auto start = std::chrono::steady_clock::now();
            auto scene = std::make_shared<const SurfelScene>(
                m_device, buildSurfels(m_light_field.views[c], m_origin, m_settings));
            m_stats.build_seconds +=
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            ++m_stats.builds;
            m_stats.surfels += scene->surfels().size();
            m_stats.bytes_built += scene->bytes();
            m_stats.bytes_resident += scene->bytes();
            m_stats.bytes_peak = std::max(m_stats.bytes_peak, m_stats.bytes_resident);
            m_scenes[c] = std::move(scene);
        } else {
            m_recent.remove(c);
        }
        m_recent.push_front(c);
        out.push_back(m_scenes[c]);
    }
    return out;
}

SceneCache::Stats SceneCache::stats() const {
    const std::lock_guard<std::mutex> lock(m_mutex);
    return m_stats;
}

}  // namespace odibr
