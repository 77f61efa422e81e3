#pragma once
// Two-layer rendering of view-dependent surfaces (view_dependent.h): the geometric layer is
// the inputs as recorded, with their flags; the parallax layer holds only the flagged pixels,
// at their parallax depth, and is traced only where the geometric layer's blended flag is set,
// so that the reflected content is never depth-tested against real surfaces. Colour blends the
// two layers by that flag; depth, weight and holes are the geometric layer's.

#include <cstdint>
#include <memory>
#include <vector>

#include "odibr/renderer.h"

namespace odibr {

class LayeredRenderer final : public Renderer {
  public:
    LayeredRenderer(std::unique_ptr<Renderer> geometric, std::unique_ptr<Renderer> parallax);

    [[nodiscard]] Film render(const Camera& view) const override;
    [[nodiscard]] Film renderPixels(const Camera& view,
                                    const std::vector<std::uint8_t>& mask) const override;
    void prepare(const std::vector<Camera>& views) const override;
    [[nodiscard]] RenderStats stats() const override;
    [[nodiscard]] const BlendSettings& blend() const override;

  private:
    // The geometric layer's film with the parallax layer blended in where it is flagged (and
    // `only` marks, when given).
    [[nodiscard]] Film blended(const Camera& view, Film film,
                               const std::vector<std::uint8_t>* only) const;

    std::unique_ptr<Renderer> m_geometric, m_parallax;
};

}  // namespace odibr
