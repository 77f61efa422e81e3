#pragma once
// Image-quality metrics on 8-bit output, as the field reports them, and the pictures that go
// with them (error histogram, error heat map).
//
// Every colour metric works on 8-bit code values: an Image holding [0, 1] values (as read from
// an 8-bit sRGB PNG) is quantized per channel to q = round(clamp(v, 0, 1) · 255). Nothing is
// linearized: like PSNR in the literature, the metrics compare the stored, gamma-encoded codes.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "odibr/camera.h"
#include "odibr/image.h"

namespace odibr {

// PSNR is capped here for identical images (JSON has no infinity).
constexpr double kMaxPsnr = 100.0;

// The 8-bit code of a [0, 1] sample.
[[nodiscard]] inline int quantize8(float v) {
    return int(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
}

// --- PSNR (psnr.cpp) ---------------------------------------------------------------------------

// PSNR over the RGB channels of two images holding [0, 1] values, each quantized to 8 bits
// first; pixels where `excluded` is non-zero are left out (pass an empty mask to use all).
// NaN when every pixel is excluded.
[[nodiscard]] double psnr8(const Image& prediction, const Image& reference,
                           const std::vector<std::uint8_t>& excluded = {});

// --- 8-bit luma (luma.cpp) ---------------------------------------------------------------------

// A single-channel 8-bit plane, row-major.
struct Luma8 {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> values;

    [[nodiscard]] int at(int x, int y) const { return values[std::size_t(y) * width + x]; }
};

// BT.601 luma of the 8-bit codes: Y = round(0.299 R + 0.587 G + 0.114 B) with R, G, B the
// quantized channels (exact integer arithmetic, halves round up); a grey pixel R = G = B = q
// has Y = q. One- and two-channel images are read as grey. This is the "greyscale" of the
// SSIM and the error histogram (MATLAB's rgb2gray on uint8 images).
[[nodiscard]] Luma8 luma8(const Image& image);

// --- SSIM (ssim.cpp) ---------------------------------------------------------------------------

// Structural similarity of Wang, Bovik, Sheikh and Simoncelli (IEEE TIP 2004), as their
// reference implementation computes it: an 11×11 gaussian window with σ = 1.5 normalized to
// unit sum, K1 = 0.01, K2 = 0.03, L = 255, so C1 = (K1 L)², C2 = (K2 L)², on 8-bit luma.
//   SSIM(x, y) = (2 μx μy + C1)(2 σxy + C2) / ((μx² + μy² + C1)(σx² + σy² + C2))
// with the local statistics weighted by the window. Border handling: only window positions
// that lie entirely inside the image are used (MATLAB filter2 'valid'; no padding, no
// downsampling), so the SSIM map has (W − 10) × (H − 10) entries and the result is their
// arithmetic mean. Every pixel takes part, holes included. NaN when the image is smaller than
// the window in either direction.
constexpr int kSsimWindow = 11;
constexpr double kSsimSigma = 1.5;
constexpr double kSsimK1 = 0.01, kSsimK2 = 0.03, kSsimL = 255.0;

[[nodiscard]] double ssim(const Luma8& x, const Luma8& y);
[[nodiscard]] double ssim8(const Image& prediction, const Image& reference);

// --- WS-PSNR (ws_psnr.cpp) ---------------------------------------------------------------------

// Weight of each row of an equirectangular image: the cosine of the latitude of the row's
// centre, latitude running linearly from Ver_range's maximum at the top edge to its minimum at
// the bottom edge. For a full ERP (±90°) this is the WS-PSNR weight of Sun, Lu and Yu (2017),
// w(j) = cos((j + 0.5 − H/2) π / H). Empty for perspective cameras.
[[nodiscard]] std::vector<double> erpRowWeights(const Camera& camera);

// Weighted-to-spherically-uniform PSNR over the RGB channels of 8-bit codes:
//   WS-MSE = Σ w(j) Σ_i Σ_c (p − r)² / (3 W Σ w(j)),  WS-PSNR = 10 log10(255² / WS-MSE),
// capped at kMaxPsnr; every pixel takes part, holes included. NaN for perspective cameras.
[[nodiscard]] double wsPsnr8(const Image& prediction, const Image& reference, const Camera& camera);

// --- Depth error (depth_error.cpp) -------------------------------------------------------------

// The p-quantile (p in [0, 1]) of `values`, interpolating linearly between order statistics:
// with the values sorted as v[0] ≤ … ≤ v[n−1] and h = (n − 1) p, the result is
// v[⌊h⌋] + (h − ⌊h⌋)(v[⌊h⌋ + 1] − v[⌊h⌋]) (Hyndman and Fan's definition 7, numpy's default;
// p = 0.5 is the usual median). NaN for no values. Takes the values by copy to reorder them.
[[nodiscard]] double quantile(std::vector<double> values, double p);

struct DepthError {
    double rel_median = std::nan("");  // median of |z_pred − z_gt| / z_gt
    double rel_p95 = std::nan("");     // 95th percentile of the same
    std::size_t pixels = 0;            // pixels compared
};

// Relative depth error of a rendered depth map (0 = hole) against ground truth (0 = invalid),
// both single-channel and in the same convention (planar z, or distance for equirectangular).
// Compared are the pixels where both depths are valid (isValidDepth) and `holes` is zero (an
// empty mask excludes nothing).
[[nodiscard]] DepthError depthError(const Image& prediction, const Image& reference,
                                    const std::vector<std::uint8_t>& holes = {});

// --- Depth-edge band (edge_band.cpp) ----------------------------------------------------------

// Relative depth jump between 3 × 3 neighbours that makes both of them depth-edge pixels.
constexpr double kEdgeBandJump = 0.05;

// The pixels of a ground-truth depth map (one channel) around its depth edges: a pixel is in
// the band (1) when one of its 3 × 3 neighbours differs from it by more than kEdgeBandJump of
// the nearer of the two, |z_a − z_b| > 0.05 · min(z_a, z_b), or when exactly one of the two has
// a valid depth (isValidDepth). Pixels outside the image are not neighbours.
[[nodiscard]] std::vector<std::uint8_t> depthEdgeBand(const Image& depth);

// --- Grey-level error histogram (error_histogram.cpp) ------------------------------------------

// Counts of the absolute luma difference |Y_pred − Y_gt| (0 … 255) over every pixel, and over
// the pixels that are not holes.
struct ErrorHistogram {
    std::array<std::uint64_t, 256> pixels{};
    std::array<std::uint64_t, 256> valid_pixels{};
};

[[nodiscard]] ErrorHistogram errorHistogram8(const Image& prediction, const Image& reference,
                                             const std::vector<std::uint8_t>& holes = {});
// CSV with the header "grey_error,pixels,valid_pixels" and one row per level 0 … 255.
[[nodiscard]] std::string errorHistogramCsv(const ErrorHistogram& histogram);
// A bar chart of the histogram (3-channel, [0, 1] values, meant for 8-bit PNG): one 2-pixel bar
// per grey error from 0 on the left to 255 on the right on a linear count axis, the non-hole
// pixels in blue and the hole pixels stacked on top in red; ticks every 32 levels, the axis
// labelled 0, 64, 128, 192, 255 and the count axis with 0 and its maximum.
[[nodiscard]] Image errorHistogramChart(const ErrorHistogram& histogram);

// --- Error heat map (heatmap.cpp) --------------------------------------------------------------

// Default full scale of the heat map in grey levels.
constexpr int kHeatmapFullScale = 64;
// The colour of holes in the heat map (8-bit RGB); it does not occur in the error colour map.
constexpr std::array<std::uint8_t, 3> kHeatmapHoleColor = {255, 0, 0};

// The viridis colour (8-bit RGB) of t in [0, 1] (clamped), by linear interpolation between
// nine samples of the map; dark blue-violet at 0, yellow at 1.
[[nodiscard]] std::array<std::uint8_t, 3> viridis8(double t);

// False-colour image (3-channel, [0, 1] values) of the per-pixel absolute luma error: error e
// grey levels gets viridis8(e / full_scale), so errors of full_scale and more are yellow;
// holes get kHeatmapHoleColor.
[[nodiscard]] Image errorHeatmap(const Image& prediction, const Image& reference,
                                 const std::vector<std::uint8_t>& holes = {},
                                 int full_scale = kHeatmapFullScale);

}  // namespace odibr
