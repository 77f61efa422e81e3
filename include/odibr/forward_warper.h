#pragma once
// The forward-warping baseline (dissertation §4.2–4.6): every valid pixel of every input
// camera whose disk window the view can look through is unprojected, projected into the
// virtual camera, weighted by the disk window and splatted with a rounding mode:
//   nearest: the pixel containing the projection;
//   four:    the four pixels whose centres surround it;
//   hybrid:  both, but a pixel that any projection landed in keeps only those (the
//            order-independent form of "fill the four neighbours when empty, always
//            overwrite the nearest").
// Per pixel the z-band rule decides which splats blend. Accumulation is exact integer
// arithmetic, so the output does not depend on thread count or input order.

#include <string>
#include <vector>

#include "odibr/lightfield.h"
#include "odibr/renderer.h"

namespace odibr {

enum class Rounding { Nearest, Four, Hybrid };
[[nodiscard]] Rounding parseRounding(const std::string& name);
[[nodiscard]] const char* roundingName(Rounding rounding);

class ForwardWarper final : public Renderer {
  public:
    ForwardWarper(const LightField& light_field, BlendSettings blend, Rounding rounding);
    [[nodiscard]] Film render(const Camera& view) const override;

  private:
    const LightField& m_light_field;
    std::vector<Camera> m_cameras;
    BlendSettings m_blend;
    Rounding m_rounding;
};

}  // namespace odibr
