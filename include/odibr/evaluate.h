#pragma once
// A rendered view against its ground truth: the figures `odibr eval` reports, which the
// player (`odibr play --gt`) and the bench report too, all computed here from the metrics of
// metrics.h.
//
// Colour is compared as stored: both images are sRGB-encoded and every metric quantizes them
// to 8-bit codes. The rendered view's hole mask excludes holes from psnr_valid and the depth
// error; the other colour figures take every pixel.

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "odibr/camera.h"
#include "odibr/film.h"
#include "odibr/image.h"
#include "odibr/lightfield.h"
#include "odibr/metrics.h"

namespace odibr {

// NaN where a figure is undefined (no valid pixel, perspective view for WS-PSNR, no depth).
struct ViewFigures {
    double psnr = std::nan("");           // every pixel
    double psnr_valid = std::nan("");     // holes excluded
    double hole_fraction = std::nan("");  // of the pixels
    double ssim = std::nan("");
    double ws_psnr = std::nan("");           // equirectangular views
    double depth_rel_median = std::nan("");  // where the render and the truth have depth
    double depth_rel_p95 = std::nan("");
    // Holes excluded, split by the truth's depth-edge band (depthEdgeBand); only where the
    // truth has depth.
    double psnr_edge = std::nan("");
    double psnr_smooth = std::nan("");
};

// Each figure with its report key, in report order.
struct FigureKey {
    const char* key;
    double ViewFigures::*member;
};
inline constexpr std::array<FigureKey, 9> kFigureKeys = {{
    {"psnr", &ViewFigures::psnr},
    {"psnr_valid", &ViewFigures::psnr_valid},
    {"hole_fraction", &ViewFigures::hole_fraction},
    {"ssim", &ViewFigures::ssim},
    {"ws_psnr", &ViewFigures::ws_psnr},
    {"depth_rel_median", &ViewFigures::depth_rel_median},
    {"depth_rel_p95", &ViewFigures::depth_rel_p95},
    {"psnr_edge", &ViewFigures::psnr_edge},
    {"psnr_smooth", &ViewFigures::psnr_smooth},
}};

// The colour of a rendered view and of its truth as the figures compare them: sRGB-encoded
// [0, 1] values, with the rendered view's hole mask (empty: no holes).
struct EncodedPair {
    Image prediction, reference;
    std::vector<std::uint8_t> holes;
};
// From linear colour, as rendered or loaded from a light field.
[[nodiscard]] EncodedPair encodedPair(const Image& rendered, const Image& truth,
                                      std::vector<std::uint8_t> holes);

// Every figure of one view; `depth` is the depth error measured beside it and `edge_band` the
// truth's depth-edge band (defaults: none, so those figures stay NaN).
[[nodiscard]] ViewFigures evaluateView(const EncodedPair& pair, const Camera& camera,
                                       const DepthError& depth = {},
                                       const std::vector<std::uint8_t>& edge_band = {});
// The same for a film against a ground-truth view held in memory, depth error included when
// both have depth, the edge band when the truth has. Throws odibr::Error when their sizes differ.
[[nodiscard]] ViewFigures evaluateFilm(const Film& film, const View& truth);

// Per figure, the mean over the views where it is defined (NaN where it is nowhere).
[[nodiscard]] ViewFigures meanFigures(const std::vector<ViewFigures>& views);

}  // namespace odibr
