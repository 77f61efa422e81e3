#pragma once
// The renderer of one frame of a render, and its thread limit, as every way of running one
// makes them (one process, or the parts of a cluster job), so that they render the same pixels.

#include <tbb/global_control.h>

#include <memory>
#include <vector>

#include "odibr/render.h"

namespace odibr {

// A limit on TBB's workers while it lives (RenderOptions::threads); none for 0.
[[nodiscard]] std::unique_ptr<tbb::global_control> threadLimit(int threads);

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
