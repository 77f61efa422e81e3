#pragma once
// The forward-warping baseline (dissertation §4.2–4.6): every valid pixel of every input
// camera whose disk window the view can look through is unprojected, projected into the
// virtual camera, weighted with the shared blending weights (blend.h) and splatted with a
// rounding mode (render.h). Per pixel the z-band rule decides which splats blend.
// The samples are computed once, input row by input row in parallel, and binned by the view
// tiles they land on; each tile then finds its pixels' nearest splats and sums the z-band behind
// them on its own, in cache and without atomic operations. The sums run in a fixed order
// (inputs by name, then by row), so the output does not depend on thread count or input order.

#include <memory>
#include <mutex>
#include <vector>

#include "odibr/lightfield.h"
#include "odibr/render.h"
#include "odibr/renderer.h"
#include "warp/warp_samples.h"

namespace odibr {

class ForwardWarper final : public Renderer {
  public:
    // A view whose binned samples would take more than max_sample_bytes is warped in bands of
    // tile rows, each taking only the samples that land in it (the inputs are read again for
    // every band); the output is the same.
    static constexpr std::size_t kMaxSampleBytes = std::size_t(512) << 20;
    ForwardWarper(std::shared_ptr<const LightField> light_field, BlendSettings blend,
                  Rounding rounding, std::size_t max_sample_bytes = kMaxSampleBytes);
    [[nodiscard]] Film render(const Camera& view) const override;
    [[nodiscard]] const BlendSettings& blend() const override { return m_blend; }

  private:
    std::shared_ptr<const LightField> m_light_field;
    std::vector<Camera> m_cameras;
    BlendSettings m_blend;
    Rounding m_rounding;
    std::size_t m_max_sample_bytes;
    // Sample buffers kept from one view to the next, so that their pages stay mapped.
    mutable std::mutex m_buffers_mutex;
    mutable std::vector<std::vector<WarpSample>> m_buffers;
};

}  // namespace odibr
