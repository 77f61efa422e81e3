#pragma once
// One renderer configuration by name, as the benchmarks take them on the command line.

#include <cstddef>
#include <string>
#include <vector>

#include "odibr/disk_window.h"
#include "odibr/render.h"

namespace odibr::bench {

// Text form: METHOD[:FALLOFF[:RADIUS[:OPTION]...]] with METHOD ray or warp, FALLOFF gaussian or
// linear, RADIUS auto, metres ("0.15") or a multiple of the rig's median camera spacing
// ("0.75x"), and OPTIONs nearest | four | hybrid (warp rounding), edge=N (ray: N × N colour
// rays on depth edges), sub=S (ray: the edge band as S × S sub-pixels), exact (ray: every active
// camera traced) and inputs=N (per view, the
// N inputs that look most nearly its way). Defaults: gaussian, auto, hybrid, edge=3, sub=2, all
// inputs.
struct Setting {
    std::string method = "ray";
    Falloff falloff = Falloff::Gaussian;
    double radius_metres = 0;  // 0 with radius_factor 0: auto
    double radius_factor = 0;  // × median spacing
    Rounding rounding = Rounding::Hybrid;
    int edge_samples = 3;
    int edge_subdivision = 2;
    bool exact = false;      // ray: every active camera traced
    std::size_t inputs = 0;  // 0 = all

    [[nodiscard]] bool isRay() const { return method == "ray"; }
    [[nodiscard]] bool autoRadius() const { return radius_metres == 0 && radius_factor == 0; }
    [[nodiscard]] std::string radiusText() const;
    [[nodiscard]] std::string text() const;  // parses back to the same setting
};
[[nodiscard]] Setting parseSetting(const std::string& text);

// The radius a setting uses for these views of these inputs.
[[nodiscard]] RadiusChoice resolveRadius(const Setting& setting, const std::vector<Camera>& inputs,
                                         const std::vector<Camera>& views);

// The pipeline's options for a setting and its chosen radius.
[[nodiscard]] RenderOptions renderOptionsOf(const Setting& setting, double radius,
                                            std::size_t max_memory_bytes);

}  // namespace odibr::bench
