#pragma once
// The renderer of one frame of a render, as every way of running one makes it (one process,
// or the parts of a cluster job), so that they render the same pixels.

#include <memory>
#include <vector>

#include "odibr/render.h"

namespace odibr {

struct FrameRenderer {
    std::unique_ptr<Renderer> renderer;  // not prepared yet
    bool layered = false;                // two layers: some input has view-dependent pixels
};

// The radius chosen for all of `views` (the options' own, else auto), the parallax layers
// found or read as the options say, and the renderer of both; `report` records the method,
// options, inputs, radius and the view-dependent step.
[[nodiscard]] FrameRenderer frameRenderer(RenderReport& report,
                                          std::shared_ptr<const LightField> light_field,
                                          const std::vector<Camera>& views,
                                          const RenderOptions& options);

}  // namespace odibr
