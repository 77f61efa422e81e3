#pragma once
// View-dependent surfaces: mirrors, glass, water. A depth map records the surface a pixel sees,
// but there the colour moves with the parallax of reflected or refracted content at another
// depth, the "parallax depth". The analysis finds, per input camera, the pixels whose own
// depth is clearly not photo-consistent with neighbouring inputs while a farther depth is, and
// that depth (a plane sweep along each pixel's ray, see docs/view-dependent.md). The renderers
// then keep two layers: the geometric one (occlusion, output depth, holes) and, seen only
// through flagged surfaces, a parallax layer of the flagged pixels at their parallax depth.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "odibr/image.h"
#include "odibr/lightfield.h"

namespace odibr {

// One input camera's analysis.
struct ParallaxLayer {
    Image flag;        // 1 channel: 1 where the pixel's colour is view-dependent, else 0
    Image depth;       // 1 channel: parallax depth (the camera's depth convention), 0 = none
    Image confidence;  // 2 channels in [0, 1]: of the flag (cost margin), of the depth (match)

    // A layer with nothing flagged may be left empty.
    [[nodiscard]] bool empty() const { return flag.empty(); }
    [[nodiscard]] std::size_t flaggedPixels() const;
};

struct AnalysisSettings {
    int neighbours = 10;             // nearest inputs compared with, axes within the angle
    double max_axis_angle_deg = 70;  // between the camera's axis and a neighbour's
    int depth_steps = 48;            // along each ray, uniform in inverse depth
    double near_factor = 0.9;        // the sweep starts at this × the pixel's own depth
    double min_texture = 0.02;       // luma σ over 5 × 5 (display-encoded) to judge a pixel
    double max_best_cost = 0.5;      // a seed's best depth matches at least this well
    double min_cost_gain = 0.3;      // ... and beats the own depth's cost by this much
    double min_depth_ratio = 1.03;   // ... at a depth this much farther than its own
    double max_outlier = 0.15;       // seeds this far (relative) from their local median go
    // Sizes in pixels of a 256-pixel-wide image, scaled with the image's width.
    double min_region_px = 30;  // smaller seed regions are specks
    double grow_px = 10;        // seeds grow this far along their surface
    double shrink_px = 1;       // the flag's border is pulled in by this much (grown pixels: + 1)
};

// The inputs of `cameras` (all when empty) analysed; entry i belongs to the light field's view
// i and is empty for cameras not analysed or with nothing flagged. TBB-parallel over cameras,
// deterministic.
[[nodiscard]] std::vector<ParallaxLayer> analyzeViews(const LightField& light_field,
                                                      const std::vector<int>& cameras = {},
                                                      const AnalysisSettings& settings = {});

// The cheap screening of every input: per camera, the share of a sparse sample of its textured
// pixels that look view-dependent against its nearest neighbours. Cameras above
// kScreeningThreshold get the full analysis. TBB-parallel over cameras, deterministic.
[[nodiscard]] std::vector<double> screenViews(const LightField& light_field,
                                              const AnalysisSettings& settings = {});
constexpr double kScreeningThreshold = 0.01;

// The analysis files of a light field in DIR: per camera with flagged pixels <Name>_vd_flag.png
// (8-bit), <Name>_vd_depth.exr, <Name>_vd_confidence.exr and a false-colour
// <Name>_vd_overview.png (colour dimmed, flagged pixels tinted by parallax depth); layers.json
// lists every camera with its flagged fraction. Each file is written atomically, layers.json
// last.
void writeParallaxLayers(const std::filesystem::path& dir, const LightField& light_field,
                         const std::vector<ParallaxLayer>& layers);
// Reads them back for this light field; odibr::Error names the file, camera and value of
// anything missing or mismatched.
[[nodiscard]] std::vector<ParallaxLayer> readParallaxLayers(const std::filesystem::path& dir,
                                                            const LightField& light_field);

// The light fields of the two layers: the geometric one (the inputs with View::flag set) and
// the parallax one (colour as given, depth the parallax depth where flagged, 0 elsewhere).
[[nodiscard]] LightField withFlags(const LightField& light_field,
                                   const std::vector<ParallaxLayer>& layers);
[[nodiscard]] LightField parallaxLightField(const LightField& light_field,
                                            const std::vector<ParallaxLayer>& layers);

}  // namespace odibr
