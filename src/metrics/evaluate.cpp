#include "odibr/evaluate.h"

#include <stdexcept>
#include <utility>

#include "odibr/error.h"
#include "odibr/image_io.h"

namespace odibr {

EncodedPair encodedPair(const Image& rendered, const Image& truth,
                        std::vector<std::uint8_t> holes) {
    return {srgbEncoded(rendered), srgbEncoded(truth), std::move(holes)};
}

namespace {

// PSNR over the non-hole pixels inside (or outside) the band.
double bandPsnr(const EncodedPair& pair, const std::vector<std::uint8_t>& band, bool inside) {
    std::vector<std::uint8_t> excluded(band.size());
    for (std::size_t p = 0; p < band.size(); ++p) {
        excluded[p] = (bool(band[p]) != inside) || (!pair.holes.empty() && pair.holes[p]);
    }
    return psnr8(pair.prediction, pair.reference, excluded);
}

}  // namespace

ViewFigures evaluateView(const EncodedPair& pair, const Camera& camera, const DepthError& depth,
                         const std::vector<std::uint8_t>& edge_band) {
    double hole_count = 0;
    for (const std::uint8_t h : pair.holes) hole_count += h;
    ViewFigures v;
    v.psnr = psnr8(pair.prediction, pair.reference);
    v.psnr_valid = psnr8(pair.prediction, pair.reference, pair.holes);
    v.hole_fraction = hole_count / double(pair.prediction.pixelCount());
    v.ssim = ssim8(pair.prediction, pair.reference);
    v.ws_psnr = wsPsnr8(pair.prediction, pair.reference, camera);
    v.depth_rel_median = depth.rel_median;
    v.depth_rel_p95 = depth.rel_p95;
    if (!edge_band.empty()) {
        if (edge_band.size() != pair.prediction.pixelCount()) {
            throw std::invalid_argument("evaluateView: edge band size differs from the image");
        }
        v.psnr_edge = bandPsnr(pair, edge_band, true);
        v.psnr_smooth = bandPsnr(pair, edge_band, false);
    }
    return v;
}

ViewFigures evaluateFilm(const Film& film, const View& truth) {
    if (film.width() != truth.color.width || film.height() != truth.color.height) {
        throw Error("", "ground truth", truth.camera().name,
                    "is " + std::to_string(truth.color.width) + "x" +
                        std::to_string(truth.color.height) + ", the render " +
                        std::to_string(film.width()) + "x" + std::to_string(film.height()));
    }
    const bool has_depth = !film.depth.pixels.empty() && !truth.depth.pixels.empty();
    const DepthError depth =
        has_depth ? depthError(film.depth, truth.depth, film.holes) : DepthError{};
    const std::vector<std::uint8_t> band =
        truth.depth.pixels.empty() ? std::vector<std::uint8_t>{} : depthEdgeBand(truth.depth);
    return evaluateView(encodedPair(film.rgb, truth.color, film.holes), truth.camera(), depth,
                        band);
}

ViewFigures meanFigures(const std::vector<ViewFigures>& views) {
    ViewFigures mean;
    for (const FigureKey& figure : kFigureKeys) {
        double sum = 0;
        std::size_t count = 0;
        for (const ViewFigures& v : views) {
            if (std::isfinite(v.*figure.member)) sum += v.*figure.member, ++count;
        }
        mean.*figure.member = count ? sum / double(count) : std::nan("");
    }
    return mean;
}

}  // namespace odibr
