#include "render/layered_renderer.h"

#include <algorithm>

namespace odibr {

namespace {

// Below this blended flag a pixel is the geometric layer's alone (half an 8-bit step).
constexpr float kMinFlag = 0.5f / 255.0f;

}  // namespace

LayeredRenderer::LayeredRenderer(std::unique_ptr<Renderer> geometric,
                                 std::unique_ptr<Renderer> parallax)
    : m_geometric(std::move(geometric)), m_parallax(std::move(parallax)) {}

Film LayeredRenderer::render(const Camera& view) const {
    return blended(view, m_geometric->render(view), nullptr);
}

Film LayeredRenderer::renderPixels(const Camera& view,
                                   const std::vector<std::uint8_t>& mask) const {
    return blended(view, m_geometric->renderPixels(view, mask), &mask);
}

Film LayeredRenderer::blended(const Camera& view, Film film,
                              const std::vector<std::uint8_t>* only) const {
    if (film.flag.empty()) return film;
    std::vector<std::uint8_t> mask(film.flag.pixelCount(), 0);
    bool any = false;
    for (std::size_t p = 0; p < mask.size(); ++p) {
        mask[p] = (!only || (*only)[p]) && !film.holes[p] && film.flag.pixels[p] >= kMinFlag;
        any = any || mask[p];
    }
    if (!any) return film;
    const Film parallax = m_parallax->renderPixels(view, mask);
    for (std::size_t p = 0; p < mask.size(); ++p) {
        if (!mask[p] || parallax.holes[p]) continue;
        const float f = std::min(1.0f, film.flag.pixels[p]);
        for (int k = 0; k < 3; ++k) {
            float& c = film.rgb.pixels[3 * p + k];
            c = (1 - f) * c + f * parallax.rgb.pixels[3 * p + k];
        }
    }
    return film;
}

void LayeredRenderer::prepare(const std::vector<Camera>& views) const {
    m_geometric->prepare(views);
    m_parallax->prepare(views);
}

RenderStats LayeredRenderer::stats() const {
    RenderStats s = m_geometric->stats();
    const RenderStats p = m_parallax->stats();
    s.rays += p.rays;
    s.camera_rays += p.camera_rays;
    s.bvh_queries += p.bvh_queries;
    s.gathered += p.gathered;
    s.scene_builds += p.scene_builds;
    s.surfels += p.surfels;
    s.scene_bytes_peak += p.scene_bytes_peak;
    s.build_seconds += p.build_seconds;
    return s;
}

const BlendSettings& LayeredRenderer::blend() const {
    return m_geometric->blend();
}

}  // namespace odibr
