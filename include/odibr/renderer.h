#pragma once
// The small interface every renderer shares: one virtual view in, one Film out. Make one with
// makeRenderer (render.h).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "odibr/blend.h"
#include "odibr/camera.h"
#include "odibr/film.h"

namespace odibr {

// What a renderer has done so far. The forward warper has no scenes and counts no queries.
struct RenderStats {
    std::size_t rays = 0;         // primary rays
    std::size_t camera_rays = 0;  // active cameras summed over the rays
    std::size_t bvh_queries = 0;  // first-hit queries in the cameras' scenes
    std::size_t gathered = 0;     // active cameras' hits taken from their depth maps instead
    std::size_t scene_builds = 0;
    std::size_t surfels = 0;
    std::size_t scene_bytes_peak = 0;
    double build_seconds = 0;
};

class Renderer {
  public:
    virtual ~Renderer() = default;
    [[nodiscard]] virtual Film render(const Camera& view) const = 0;
    // The pixels where `mask` (one entry per pixel, row-major) is non-zero; the others may be
    // left holes. A renderer that cannot skip pixels renders them all.
    [[nodiscard]] virtual Film renderPixels(const Camera& view,
                                            const std::vector<std::uint8_t>& mask) const {
        (void)mask;
        return render(view);
    }
    // Gets ready for these views ahead of rendering them (the ray renderer builds their surfel
    // scenes when they fit in its memory budget together). Throws odibr::Error, naming the
    // bytes needed, when some view alone cannot be rendered within the budget.
    virtual void prepare(const std::vector<Camera>& views) const { (void)views; }
    [[nodiscard]] virtual RenderStats stats() const { return {}; }
    // The window and z-band the renderer blends with.
    [[nodiscard]] virtual const BlendSettings& blend() const = 0;
};

}  // namespace odibr
