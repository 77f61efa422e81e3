#pragma once
// The small interface every renderer shares: one virtual view in, one Film out.

#include "odibr/camera.h"
#include "odibr/disk_window.h"
#include "odibr/film.h"
#include "odibr/zband.h"

namespace odibr {

// How the renderers weigh and keep samples.
struct BlendSettings {
    DiskWindow window;
    float zband = kDefaultZBand;
};

class Renderer {
  public:
    virtual ~Renderer() = default;
    [[nodiscard]] virtual Film render(const Camera& view) const = 0;
};

}  // namespace odibr
