#pragma once
// The forward-warping baseline (dissertation §4.2–4.6): every valid pixel of every input
// camera whose disk window the view can look through is unprojected, projected into the
// virtual camera, weighted with the shared blending weights (blend.h) and splatted with a
// rounding mode (render.h). Per pixel the z-band rule decides which splats blend.
// Accumulation is exact integer arithmetic, so the output does not depend on thread count or
// input order.

#include <memory>
#include <vector>

#include "odibr/lightfield.h"
#include "odibr/render.h"
#include "odibr/renderer.h"

namespace odibr {

class ForwardWarper final : public Renderer {
  public:
    ForwardWarper(std::shared_ptr<const LightField> light_field, BlendSettings blend,
                  Rounding rounding);
    [[nodiscard]] Film render(const Camera& view) const override;
    [[nodiscard]] const BlendSettings& blend() const override { return m_blend; }

  private:
    std::shared_ptr<const LightField> m_light_field;
    std::vector<Camera> m_cameras;
    BlendSettings m_blend;
    Rounding m_rounding;
};

}  // namespace odibr
