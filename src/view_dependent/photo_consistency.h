#pragma once
// Photo-consistency along the rays of one input camera: for every pixel, how well its
// neighbouring inputs agree with its colour at its own depth and at the best of a sweep of
// farther depths. The cost of a depth for one neighbour compares 5 × 5 patches of
// display-encoded colour: 1 − ZNCC of luma plus 4 × the mean absolute difference of the patch
// means; over neighbours it is the mean of the best half of those that see the point (at
// least two).

#include <array>
#include <vector>

#include "odibr/lightfield.h"
#include "odibr/view_dependent.h"

namespace odibr::vd {

// One input, display-encoded: per pixel luma, r, g, b (interleaved for bilinear samples).
struct AnalysisImage {
    int width = 0, height = 0;
    std::vector<std::array<float, 4>> lrgb;
};
[[nodiscard]] AnalysisImage analysisImageOf(const View& view);

// The inputs camera `ref` is compared with: the nearest `settings.neighbours` by centre whose
// axes lie within the angle of its own (omnidirectional cameras always qualify).
[[nodiscard]] std::vector<int> analysisNeighbours(const std::vector<Camera>& cameras, int ref,
                                                  const AnalysisSettings& settings);

// The farthest depth a sweep reaches: a multiple of the farthest depth any input records.
[[nodiscard]] double sweepFar(const LightField& light_field);

constexpr float kNotJudged = 1e30f;

// Per pixel of the reference camera, what the flag is decided on.
struct SweepEvidence {
    int width = 0, height = 0;
    std::vector<float> texture;     // luma σ over the 5 × 5 patch
    std::vector<float> own_cost;    // at the pixel's own depth; kNotJudged where not judged
    std::vector<float> best_cost;   // the best over the sweep; kNotJudged where not judged
    std::vector<float> best_depth;  // where it was found (sub-step), 0 where not judged
};

// `images` is indexed by camera and must hold `ref` and its neighbours; `sweep_far` is
// sweepFar(light_field).
[[nodiscard]] SweepEvidence sweepView(const LightField& light_field,
                                      const std::vector<AnalysisImage>& images, int ref,
                                      const std::vector<int>& neighbours,
                                      const AnalysisSettings& settings, double sweep_far);

// Whether a pixel's evidence makes it a seed of the flag.
[[nodiscard]] bool isSeed(const SweepEvidence& evidence, std::size_t pixel, float own_depth,
                          const AnalysisSettings& settings);

// The seed test at a sparse grid of pixels (every `stride`-th of each axis), with fewer depths
// and neighbours than the full sweep: the share of the textured sample pixels that pass it.
[[nodiscard]] double seedShareOfSample(const LightField& light_field,
                                       const std::vector<AnalysisImage>& images, int ref,
                                       const std::vector<int>& neighbours,
                                       const AnalysisSettings& settings, int stride,
                                       double sweep_far);

}  // namespace odibr::vd
