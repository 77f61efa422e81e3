#pragma once
// The surfel ray renderer, odibr's main renderer. Every input view's valid pixels are a set of
// oriented-disc surfels in an Embree scene of their own. For each ray of the virtual camera
// the renderer finds the cameras whose disk window the ray crosses, takes the first surfel
// hit in each of their scenes, samples that camera's colour where the hit projects
// (bilinear over the pixels that lie on the hit surfel's surface, so colour never bleeds
// across depth edges), and blends the hits within the z-band of the nearest with the
// shared blending weights (blend.h). Tiles of the image run in parallel; scenes are built
// lazily, only for cameras a requested view can activate, and kept under a memory budget.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "odibr/lightfield.h"
#include "odibr/render.h"
#include "odibr/renderer.h"

namespace odibr {

// The pipeline's options (RenderOptions) as the ray renderer takes them, with their defaults.
struct RaySettings {
    BlendSettings blend;
    SurfelSettings surfels;
    std::size_t max_memory_bytes = 0;  // scene budget; 0 = a share of the machine's memory
    int tile_size = RenderOptions{}.tile_size;
    // Colour of pixels on a depth edge of the view from at least n × n stratified rays; depth
    // always comes from the centre ray.
    int edge_samples_per_axis = RenderOptions{}.edge_samples_per_axis;
    // The edge band at s × s sub-pixels; with n = s = 1 the centre rays alone.
    int edge_subdivision = RenderOptions{}.edge_subdivision;
    // Every active camera traced.
    bool exact = RenderOptions{}.exact;
};

// Conservative size of the surfel scenes of every view of a light field (before any is built).
[[nodiscard]] std::size_t estimatedSceneBytes(const LightField& light_field);

// The ray renderer's settings for pipeline options and a chosen radius.
[[nodiscard]] RaySettings raySettingsOf(const RenderOptions& options, double radius);

class RayRenderer final : public Renderer {
  public:
    RayRenderer(std::shared_ptr<const LightField> light_field, RaySettings settings);
    ~RayRenderer() override;

    [[nodiscard]] Film render(const Camera& view) const override;
    [[nodiscard]] Film renderPixels(const Camera& view,
                                    const std::vector<std::uint8_t>& mask) const override;
    // Builds the scenes that these views can activate, ahead of rendering them, when they fit
    // in the memory budget together. Throws odibr::Error, naming the bytes needed, when some
    // view alone needs more than the budget.
    void prepare(const std::vector<Camera>& views) const override;
    [[nodiscard]] RenderStats stats() const override;
    [[nodiscard]] const BlendSettings& blend() const override;

    // render()'s visibility alone, for benchmarks: the same first-hit queries and gathered hits
    // (the depth edges found from the hits' window-weighted depth), no colour; returns the
    // number of hits kept.
    [[nodiscard]] std::size_t traceOnly(const Camera& view) const;
    // Bytes of the surfel scenes a view needs (estimated for scenes not built yet).
    [[nodiscard]] std::size_t sceneBytesFor(const Camera& view) const;

  private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

}  // namespace odibr
