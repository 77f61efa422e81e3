// Image-quality metrics against values derived by hand (closed forms written out beside each
// test) or computed by a second, deliberately naive implementation; and odibr eval end to end.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>
#include <tuple>

#include "odibr/camera_json.h"
#include "odibr/error.h"
#include "odibr/evaluate.h"
#include "odibr/film.h"
#include "odibr/image_io.h"
#include "odibr/metrics.h"
#include "test_support.h"

namespace odibr {
namespace {

namespace fs = std::filesystem;

constexpr double kC1 = (0.01 * 255) * (0.01 * 255);  // 6.5025
constexpr double kC2 = (0.03 * 255) * (0.03 * 255);  // 58.5225

// A grey RGB image whose 8-bit code at (x, y) is code(x, y).
Image greyImage(int w, int h, const std::function<int(int, int)>& code) {
    Image image(w, h, 3);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            for (int c = 0; c < 3; ++c) image.at(x, y, c) = float(code(x, y)) / 255.0f;
        }
    }
    return image;
}

// A fixed texture of codes in [40, 190).
int texture(int x, int y) {
    return 40 + (x * 7 + y * 13 + (x * y) % 11) % 150;
}

// A deterministic ±1 pattern (a 32-bit LCG's top bit).
int plusMinus(int x, int y) {
    const std::uint32_t s = std::uint32_t(x) * 2654435761u ^ std::uint32_t(y) * 40503u;
    return ((s * 1103515245u + 12345u) >> 31) ? 1 : -1;
}

// The 1-D gaussian of the SSIM window, normalized; the 2-D window is its outer product.
std::vector<double> gaussian1d() {
    std::vector<double> g(11);
    for (int u = -5; u <= 5; ++u) g[u + 5] = std::exp(-double(u * u) / (2 * 1.5 * 1.5));
    const double sum = std::accumulate(g.begin(), g.end(), 0.0);
    for (double& v : g) v /= sum;
    return g;
}

// SSIM the slow way: for every window position the 121 weights of the 2-D gaussian, built and
// normalized directly, then two-pass moments (mean first, then central moments).
double ssimDirect(const Luma8& a, const Luma8& b) {
    double weights[11][11], total = 0;
    for (int v = 0; v < 11; ++v) {
        for (int u = 0; u < 11; ++u) {
            weights[v][u] = std::exp(-double((u - 5) * (u - 5) + (v - 5) * (v - 5)) / 4.5);
            total += weights[v][u];
        }
    }
    double sum = 0;
    int positions = 0;
    for (int y0 = 0; y0 + 11 <= a.height; ++y0) {
        for (int x0 = 0; x0 + 11 <= a.width; ++x0) {
            double mx = 0, my = 0;
            for (int v = 0; v < 11; ++v) {
                for (int u = 0; u < 11; ++u) {
                    mx += weights[v][u] / total * a.at(x0 + u, y0 + v);
                    my += weights[v][u] / total * b.at(x0 + u, y0 + v);
                }
            }
            double vx = 0, vy = 0, cxy = 0;
            for (int v = 0; v < 11; ++v) {
                for (int u = 0; u < 11; ++u) {
                    const double w = weights[v][u] / total;
                    const double dx = a.at(x0 + u, y0 + v) - mx, dy = b.at(x0 + u, y0 + v) - my;
                    vx += w * dx * dx, vy += w * dy * dy, cxy += w * dx * dy;
                }
            }
            sum += (2 * mx * my + kC1) * (2 * cxy + kC2) /
                   ((mx * mx + my * my + kC1) * (vx + vy + kC2));
            ++positions;
        }
    }
    return sum / positions;
}

// ---------------------------------------------------------------------------------------------
// PSNR

TEST(Psnr, ConstantOffsetMatchesClosedForm) {
    // Every channel of every pixel off by 5 codes: MSE = 25, PSNR = 10 log10(255² / 25)
    // = 20 log10(51) = 34.1514 dB.
    const Image reference = greyImage(37, 23, texture);
    const Image prediction = greyImage(37, 23, [](int x, int y) { return texture(x, y) + 5; });
    EXPECT_NEAR(psnr8(prediction, reference), 34.1514, 0.005);
    EXPECT_NEAR(psnr8(reference, prediction), 34.1514, 0.005);
    EXPECT_EQ(psnr8(reference, reference), kMaxPsnr);
}

TEST(Psnr, MixedOffsetsAndExcludedPixels) {
    // Offsets 3 and 4 on alternating columns: MSE = (9 + 16) / 2 = 12.5, PSNR = 10 log10(65025 /
    // 12.5) = 10 log10(5202) = 37.1617 dB. Excluded pixels (off by 100) do not count.
    const int w = 20, h = 10;
    const Image reference = greyImage(w, h, texture);
    const Image prediction = greyImage(
        w, h, [](int x, int y) { return texture(x, y) + (y == 0 ? 60 : (x % 2 ? 3 : 4)); });
    std::vector<std::uint8_t> excluded(std::size_t(w) * h, 0);
    for (int x = 0; x < w; ++x) excluded[std::size_t(x)] = 1;
    EXPECT_NEAR(psnr8(prediction, reference, excluded), 37.1617, 0.005);
    EXPECT_TRUE(std::isnan(psnr8(prediction, reference, std::vector<std::uint8_t>(w * h, 1))));
}

// ---------------------------------------------------------------------------------------------
// Luma

TEST(Luma, Bt601OnEightBitCodes) {
    Image image(6, 1, 3);
    const int codes[6][3] = {{255, 0, 0},  {0, 255, 0},  {0, 0, 255},
                             {77, 77, 77}, {10, 20, 30}, {0, 0, 250}};
    for (int x = 0; x < 6; ++x) {
        for (int c = 0; c < 3; ++c) image.at(x, 0, c) = codes[x][c] / 255.0f;
    }
    const Luma8 y = luma8(image);
    // 76.245 → 76, 149.685 → 150, 29.07 → 29, grey stays, 2.99 + 11.74 + 3.42 = 18.15 → 18,
    // 0.114 · 250 = 28.5 → 29 (halves round up).
    EXPECT_EQ(y.at(0, 0), 76);
    EXPECT_EQ(y.at(1, 0), 150);
    EXPECT_EQ(y.at(2, 0), 29);
    EXPECT_EQ(y.at(3, 0), 77);
    EXPECT_EQ(y.at(4, 0), 18);
    EXPECT_EQ(y.at(5, 0), 29);
}

// ---------------------------------------------------------------------------------------------
// SSIM

TEST(Ssim, WindowIsTheReferenceGaussian) {
    // The centre of MATLAB's fspecial('gaussian', 11, 1.5) is 0.0708 (0.070762...).
    const std::vector<double> g = gaussian1d();
    EXPECT_NEAR(g[5] * g[5], 0.0707622, 1e-7);
}

TEST(Ssim, ImageAgainstItselfIsOne) {
    const Image image = greyImage(40, 30, [](int x, int y) {
        return std::clamp(texture(x, y) + 30 * plusMinus(x, y), 0, 255);
    });
    EXPECT_DOUBLE_EQ(ssim8(image, image), 1.0);
}

TEST(Ssim, ConstantImagesWithDifferentMeans) {
    // σx = σy = σxy = 0, so SSIM = (2 μx μy + C1) / (μx² + μy² + C1) · C2 / C2
    // = (24000 + 6.5025) / (24400 + 6.5025) = 0.983611 for μx = 100, μy = 120.
    const Image x = greyImage(16, 13, [](int, int) { return 100; });
    const Image y = greyImage(16, 13, [](int, int) { return 120; });
    EXPECT_NEAR(ssim8(x, y), 0.983611, 1e-6);
    EXPECT_NEAR(ssim8(x, y), (2.0 * 100 * 120 + kC1) / (100.0 * 100 + 120.0 * 120 + kC1), 1e-12);
}

TEST(Ssim, SingleImpulseMatchesClosedForm) {
    // y = a everywhere; x = a except x = a + D at one pixel. A window whose weight at the
    // impulse is w has μx = a + D w, μy = a, σx² = D² w (1 − w), σy² = σxy = 0, hence
    //   f(w) = (2 a (a + D w) + C1) / ((a + D w)² + a² + C1) · C2 / (D² w (1 − w) + C2),
    // and windows that miss the impulse score 1. On 31×31 with the impulse at (15, 15) every
    // one of the 21 × 21 window positions is valid and the 11 × 11 positions with centres in
    // [10, 20]² see it with weight g(u) g(v). For a = D = 100 this is 0.918009.
    const int a = 100, d = 100;
    const Image y = greyImage(31, 31, [&](int, int) { return a; });
    const Image x = greyImage(31, 31, [&](int i, int j) { return i == 15 && j == 15 ? a + d : a; });
    const std::vector<double> g = gaussian1d();
    double sum = 441 - 121;
    for (int v = 0; v < 11; ++v) {
        for (int u = 0; u < 11; ++u) {
            const double w = g[u] * g[v], mx = a + d * w;
            sum += (2.0 * a * mx + kC1) / (mx * mx + double(a) * a + kC1) * kC2 /
                   (double(d) * d * w * (1 - w) + kC2);
        }
    }
    EXPECT_NEAR(sum / 441, 0.918009, 1e-6);
    EXPECT_NEAR(ssim8(x, y), sum / 441, 1e-9);
    EXPECT_NEAR(ssim8(y, x), sum / 441, 1e-9);
}

TEST(Ssim, AntiCorrelatedCheckerboardMatchesClosedForm) {
    // x = a + d s, y = a − d s with s = (−1)^(i+j). With α = Σu g(u) (−1)^u (1.3876e-4) the
    // window's mean of s at a centre of sign s0 is s0 α², of s² is 1, so for either sign
    //   μx,y = a ± d α² s0, σx² = σy² = d² (1 − α⁴) = −σxy,
    //   SSIM = (2 (a² − d² α⁴) + C1) / (2 a² + 2 d² α⁴ + C1) · (C2 − 2 v) / (2 v + C2), v = d²(1 −
    //   α⁴)
    // which for a = 128, d = 10 is −0.547254.
    const int a = 128, d = 10;
    const auto sign = [](int i, int j) { return (i + j) % 2 ? -1 : 1; };
    const Image x = greyImage(21, 25, [&](int i, int j) { return a + d * sign(i, j); });
    const Image y = greyImage(21, 25, [&](int i, int j) { return a - d * sign(i, j); });
    const std::vector<double> g = gaussian1d();
    double alpha = 0;
    for (int u = 0; u < 11; ++u) alpha += (u % 2 ? -1 : 1) * g[u];
    const double a4 = std::pow(alpha, 4), v = d * d * (1 - a4);
    const double expected = (2 * (a * a - d * d * a4) + kC1) /
                            (2.0 * a * a + 2 * d * d * a4 + kC1) * (kC2 - 2 * v) / (2 * v + kC2);
    EXPECT_NEAR(expected, -0.547254, 1e-6);
    EXPECT_NEAR(ssim8(x, y), expected, 1e-9);
}

TEST(Ssim, KnownImageWithNoiseMatchesDirectComputation) {
    // A texture against itself with a deterministic ±12 pattern, on colour (not grey) pixels so
    // that the luma conversion takes part, against the naive implementation above.
    Image reference(47, 38, 3), prediction(47, 38, 3);
    for (int j = 0; j < 38; ++j) {
        for (int i = 0; i < 47; ++i) {
            const int t = texture(i, j), n = 12 * plusMinus(i, j);
            const int rgb[3] = {t, 255 - t, (t * 3) % 256};
            for (int c = 0; c < 3; ++c) {
                reference.at(i, j, c) = rgb[c] / 255.0f;
                prediction.at(i, j, c) = std::clamp(rgb[c] + n, 0, 255) / 255.0f;
            }
        }
    }
    const double direct = ssimDirect(luma8(prediction), luma8(reference));
    EXPECT_GT(direct, 0.3);
    EXPECT_LT(direct, 0.99);
    EXPECT_NEAR(ssim8(prediction, reference), direct, 1e-10);
}

TEST(Ssim, UndefinedBelowWindowSize) {
    const Image small = greyImage(10, 40, texture);
    EXPECT_TRUE(std::isnan(ssim8(small, small)));
    const Image exact = greyImage(11, 11, texture);
    EXPECT_DOUBLE_EQ(ssim8(exact, exact), 1.0);
}

// ---------------------------------------------------------------------------------------------
// WS-PSNR

Camera erpCamera(int w, int h, double ver_min = -90, double ver_max = 90) {
    Camera c;
    c.projection = Projection::Equirectangular;
    c.width = w, c.height = h;
    c.ver_min_deg = ver_min, c.ver_max_deg = ver_max;
    return c;
}

TEST(WsPsnr, RowWeightsAreCosLatitude) {
    // Full ERP: w(j) = cos((j + 0.5 − H/2) π / H).
    const std::vector<double> full = erpRowWeights(erpCamera(12, 6));
    ASSERT_EQ(full.size(), 6u);
    for (int j = 0; j < 6; ++j) EXPECT_NEAR(full[j], std::cos((j + 0.5 - 3) * M_PI / 6), 1e-12);
    // Ver_range [0, 90] on two rows: row centres at latitudes 67.5° and 22.5°.
    const std::vector<double> upper = erpRowWeights(erpCamera(4, 2, 0, 90));
    ASSERT_EQ(upper.size(), 2u);
    EXPECT_NEAR(upper[0], std::cos(67.5 * M_PI / 180), 1e-12);
    EXPECT_NEAR(upper[1], std::cos(22.5 * M_PI / 180), 1e-12);
    Camera perspective;
    perspective.width = perspective.height = 4;
    EXPECT_TRUE(erpRowWeights(perspective).empty());
}

TEST(WsPsnr, EqualsPsnrWhenErrorIsUniformAcrossRows) {
    const Camera camera = erpCamera(32, 16);
    const Image reference = greyImage(32, 16, texture);
    const Image prediction = greyImage(32, 16, [](int x, int y) { return texture(x, y) + 7; });
    EXPECT_NEAR(wsPsnr8(prediction, reference, camera), psnr8(prediction, reference), 1e-9);
    // Per-row mean squared error equal in every row, though not per pixel.
    const Image mixed =
        greyImage(32, 16, [](int x, int y) { return texture(x, y) + (x % 2 ? 2 : 9); });
    EXPECT_NEAR(wsPsnr8(mixed, reference, camera), psnr8(mixed, reference), 1e-9);
    EXPECT_NEAR(wsPsnr8(mixed, reference, erpCamera(32, 16, -20, 65)), psnr8(mixed, reference),
                1e-9);
}

TEST(WsPsnr, ErrorInOneRowMatchesClosedForm) {
    // H = 4 full ERP: weights c1 = cos 67.5°, c2 = cos 22.5°, c2, c1. An error of 8 codes in
    // row 0 only gives WS-MSE = 64 c1 / (2 c1 + 2 c2), WS-PSNR = 10 log10(65025 (2 c1 + 2 c2) /
    // (64 c1)) = 38.4122 dB, where the unweighted PSNR is 10 log10(65025 · 4 / 64) = 36.0896 dB.
    const Image reference = greyImage(8, 4, texture);
    const Image prediction =
        greyImage(8, 4, [](int x, int y) { return texture(x, y) + (y ? 0 : 8); });
    EXPECT_NEAR(wsPsnr8(prediction, reference, erpCamera(8, 4)), 38.4122, 0.005);
    EXPECT_NEAR(psnr8(prediction, reference), 36.0896, 0.005);
}

TEST(WsPsnr, UndefinedForPerspective) {
    Camera perspective;
    perspective.width = 8, perspective.height = 4;
    const Image image = greyImage(8, 4, texture);
    EXPECT_TRUE(std::isnan(wsPsnr8(image, image, perspective)));
    EXPECT_EQ(wsPsnr8(image, image, erpCamera(8, 4)), kMaxPsnr);
}

// ---------------------------------------------------------------------------------------------
// Depth error

TEST(DepthError, QuantileInterpolatesBetweenOrderStatistics) {
    EXPECT_DOUBLE_EQ(quantile({3, 1, 2}, 0.5), 2.0);
    EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.5), 2.5);
    // h = 3 · 0.95 = 2.85: 3 + 0.85 (4 − 3).
    EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.95), 3.85);
    EXPECT_DOUBLE_EQ(quantile({7}, 0.95), 7.0);
    EXPECT_TRUE(std::isnan(quantile({}, 0.5)));
}

TEST(DepthError, PercentilesOnSyntheticPair) {
    // 101 compared pixels with relative errors k / 1000, k = 0 … 100, in scrambled order:
    // median k = 50 → 0.05; 95th percentile h = 100 · 0.95 = 95 → 0.095. Holes, invalid
    // predictions and invalid ground truth (each with huge errors) are left out.
    const int w = 13, h = 9;  // 117 pixels: 101 compared + 16 excluded
    Image reference(w, h, 1), prediction(w, h, 1);
    std::vector<std::uint8_t> holes(std::size_t(w) * h, 0);
    for (int p = 0; p < w * h; ++p) {
        const float z = 0.5f + 0.25f * float(p % 7);
        reference.pixels[p] = z;
        if (p < 101) {
            const int k = (p * 37) % 101;  // a permutation of 0 … 100
            prediction.pixels[p] = float(double(z) * (1 + (p % 2 ? 1 : -1) * k / 1000.0));
        } else if (p < 106) {
            prediction.pixels[p] = 10 * z, holes[p] = 1;
        } else if (p < 111) {
            prediction.pixels[p] = 0;  // a hole without a mask entry
        } else {
            prediction.pixels[p] = 10 * z, reference.pixels[p] = p % 2 ? 0.0f : NAN;
        }
    }
    const DepthError e = depthError(prediction, reference, holes);
    EXPECT_EQ(e.pixels, 101u);
    EXPECT_NEAR(e.rel_median, 0.050, 1e-6);
    EXPECT_NEAR(e.rel_p95, 0.095, 1e-6);
    const DepthError none = depthError(prediction, reference, std::vector<std::uint8_t>(w * h, 1));
    EXPECT_EQ(none.pixels, 0u);
    EXPECT_TRUE(std::isnan(none.rel_median));
    EXPECT_TRUE(std::isnan(none.rel_p95));
}

// ---------------------------------------------------------------------------------------------
// Histogram and heat map

TEST(ErrorHistogram, CountsSumToPixelCount) {
    const int w = 30, h = 20;
    const Image reference = greyImage(w, h, texture);
    const Image prediction =
        greyImage(w, h, [](int x, int y) { return x < 5 ? 0 : texture(x, y) + (y % 3); });
    std::vector<std::uint8_t> holes(std::size_t(w) * h, 0);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < 5; ++x) holes[std::size_t(y) * w + x] = 1;
    }
    const ErrorHistogram hist = errorHistogram8(prediction, reference, holes);
    const auto total = std::accumulate(hist.pixels.begin(), hist.pixels.end(), std::uint64_t(0));
    const auto valid =
        std::accumulate(hist.valid_pixels.begin(), hist.valid_pixels.end(), std::uint64_t(0));
    EXPECT_EQ(total, std::uint64_t(w * h));
    EXPECT_EQ(valid, std::uint64_t((w - 5) * h));
    // Non-hole rows y % 3 = 0, 1, 2 carry errors 0, 1, 2 on 7, 7 and 6 of the 20 rows.
    EXPECT_EQ(hist.valid_pixels[0], 25u * 7);
    EXPECT_EQ(hist.valid_pixels[1], 25u * 7);
    EXPECT_EQ(hist.valid_pixels[2], 25u * 6);

    const std::string csv = errorHistogramCsv(hist);
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 257);
    EXPECT_EQ(csv.rfind("grey_error,pixels,valid_pixels\n0,175,175\n1,175,175\n2,150,150\n", 0),
              0u);

    const Image chart = errorHistogramChart(hist);
    EXPECT_EQ(chart.channels, 3);
    EXPECT_GT(chart.width, 512);
    EXPECT_GT(chart.height, 200);
    const Image again = errorHistogramChart(hist);
    EXPECT_EQ(chart.pixels, again.pixels);
}

TEST(ErrorHeatmap, HolesAreDistinctAndErrorsFollowTheScale) {
    for (int e = 0; e < 256; ++e) EXPECT_NE(viridis8(e / 64.0), kHeatmapHoleColor) << e;
    EXPECT_EQ(viridis8(0), (std::array<std::uint8_t, 3>{68, 1, 84}));
    EXPECT_EQ(viridis8(1), (std::array<std::uint8_t, 3>{253, 231, 37}));
    EXPECT_EQ(viridis8(0.5), (std::array<std::uint8_t, 3>{33, 145, 140}));

    const Image reference = greyImage(3, 1, [](int, int) { return 100; });
    const Image prediction = greyImage(3, 1, [](int x, int) {
        return x == 0 ? 100 : x == 1 ? 132 : 250;
    });
    const Image map = errorHeatmap(prediction, reference, {0, 0, 1});
    const auto code = [&](int x, int c) { return int(std::lround(map.at(x, 0, c) * 255)); };
    const auto half = viridis8(0.5);  // error 32 of full scale 64
    for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(code(0, c), viridis8(0)[c]);
        EXPECT_EQ(code(1, c), half[c]);
        EXPECT_EQ(code(2, c), kHeatmapHoleColor[c]);
    }
}

// ---------------------------------------------------------------------------------------------
// odibr eval end to end

void writeCodes(const fs::path& file, const Image& image) {
    writeImageFile(file, image, SampleType::Uint8);
}

CameraEntry entryOf(const std::string& name, Projection projection, int w, int h) {
    CameraEntry e;
    Camera& c = e.camera;
    c.name = name, c.projection = projection, c.width = w, c.height = h;
    c.fx = c.fy = 20, c.cx = w / 2.0, c.cy = h / 2.0;
    c.depth_near = 0.5, c.depth_far = 10;
    return e;
}

// A ground-truth light field with a perspective view P (colour and depth) and an
// equirectangular view E (colour only), and a rendered folder for both:
//   P: 24×20, colour = gt + 6 codes, the 4 left columns holes (black), depth = gt · 1.02 with
//      0 in the holes and 10 pixels where the ground truth is invalid;
//   E: 32×16, colour = gt + 3 codes, no hole mask, no ground-truth depth.
struct EvalScene {
    test::ScratchDir gt{"eval-gt"}, pred{"eval-pred"};
    static constexpr int kPw = 24, kPh = 20, kEw = 32, kEh = 16;

    EvalScene() {
        CameraList gt_list, pred_list;
        for (const auto& [name, projection, w, h] :
             {std::tuple{"P", Projection::Perspective, kPw, kPh},
              std::tuple{"E", Projection::Equirectangular, kEw, kEh}}) {
            CameraEntry g = entryOf(name, projection, w, h);
            g.color_file = std::string(name) + "_color.png";
            gt_list.cameras.push_back(g);
            CameraEntry p = entryOf(name, projection, w, h);
            p.color_file = filmFilesOf(name).color;
            p.depth_file = filmFilesOf(name).depth;
            pred_list.cameras.push_back(p);
        }
        writeCameraList(gt / "cameras.json", gt_list);
        writeCameraList(pred / "cameras.json", pred_list);

        writeCodes(gt / "P_color.png", greyImage(kPw, kPh, texture));
        writeCodes(pred / "P.png",
                   greyImage(kPw, kPh, [](int x, int y) { return x < 4 ? 0 : texture(x, y) + 6; }));
        Image holes(kPw, kPh, 1), gt_depth(kPw, kPh, 1), pred_depth(kPw, kPh, 1);
        for (int y = 0; y < kPh; ++y) {
            for (int x = 0; x < kPw; ++x) {
                const float z = 1.0f + 0.125f * float(x) + 0.0625f * float(y);
                holes.at(x, y) = x < 4 ? 1.0f : 0.0f;
                gt_depth.at(x, y) = (y == 7 && x >= 10 && x < 20) ? 0.0f : z;
                pred_depth.at(x, y) = x < 4 ? 0.0f : float(double(z) * 1.02);
            }
        }
        writeCodes(pred / "P_holes.png", holes);
        writeImageFile(gt / "P_depth.exr", gt_depth, SampleType::Float);
        writeImageFile(pred / "P_depth.exr", pred_depth, SampleType::Float);

        writeCodes(gt / "E_color.png", greyImage(kEw, kEh, texture));
        writeCodes(pred / "E.png",
                   greyImage(kEw, kEh, [](int x, int y) { return texture(x, y) + 3; }));
    }
};

// ---------------------------------------------------------------------------------------------
// One view's figures

TEST(Evaluate, FilmFiguresAreTheMetricsOnEncodedColour) {
    const int w = 24, h = 16;
    Film film(w, h);
    film.rgb =
        srgbDecoded(greyImage(w, h, [](int x, int y) { return x < 4 ? 0 : texture(x, y) + 6; }));
    View truth;
    truth.entry = entryOf("P", Projection::Perspective, w, h);
    truth.color = srgbDecoded(greyImage(w, h, texture));
    truth.depth = Image(w, h, 1);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            film.holes[std::size_t(y) * w + x] = x < 4;
            truth.depth.at(x, y) = 1.0f + 0.125f * float(x);
            film.depth.at(x, y) = x < 4 ? 0.0f : 1.02f * truth.depth.at(x, y);
        }
    }
    const ViewFigures v = evaluateFilm(film, truth);
    const Image p = srgbEncoded(film.rgb), r = srgbEncoded(truth.color);
    EXPECT_EQ(v.psnr, psnr8(p, r));
    EXPECT_EQ(v.psnr_valid, psnr8(p, r, film.holes));
    EXPECT_EQ(v.hole_fraction, 4.0 / 24.0);
    EXPECT_EQ(v.ssim, ssim8(p, r));
    EXPECT_TRUE(std::isnan(v.ws_psnr));  // perspective
    const DepthError depth = depthError(film.depth, truth.depth, film.holes);
    EXPECT_EQ(v.depth_rel_median, depth.rel_median);
    EXPECT_EQ(v.depth_rel_p95, depth.rel_p95);
    EXPECT_NEAR(v.depth_rel_median, 0.02, 1e-6);

    film.depth = Image();  // no rendered depth: no depth figures
    EXPECT_TRUE(std::isnan(evaluateFilm(film, truth).depth_rel_median));
    truth.color = Image(w + 1, h, 3);
    EXPECT_THROW((void)evaluateFilm(film, truth), Error);
}

TEST(Evaluate, MeanSkipsUndefinedFigures) {
    ViewFigures a, b;
    a.psnr = 30, b.psnr = 40;
    a.ssim = 0.5;
    const ViewFigures mean = meanFigures({a, b});
    EXPECT_EQ(mean.psnr, 35);
    EXPECT_EQ(mean.ssim, 0.5);
    EXPECT_TRUE(std::isnan(mean.ws_psnr));
}

std::vector<std::string> filesIn(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& f : fs::directory_iterator(dir)) names.push_back(f.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

TEST(EvalCli, ReportsEveryMetricAndWritesPictures) {
    const EvalScene scene;
    const test::ScratchDir out("eval-out");
    const fs::path json = out / "eval.json", pictures = out / "pictures";
    const auto run = test::runOdibr(
        "eval " + scene.pred.path().string() + " " + scene.gt.path().string() + " --json " +
        json.string() + " --heatmap --histogram --edge-mask --out " + pictures.string());
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const auto report = nlohmann::json::parse(test::readText(json));
    ASSERT_EQ(report["views"].size(), 2u);
    const auto& p = report["views"][0];
    const auto& e = report["views"][1];
    EXPECT_EQ(p["name"], "P");
    EXPECT_EQ(e["name"], "E");

    // P: holes excluded, every pixel is off by 6: 20 log10(255 / 6) = 32.5680 dB.
    EXPECT_NEAR(p["psnr_valid"].get<double>(), 32.5680, 0.005);
    EXPECT_NEAR(p["hole_fraction"].get<double>(), 4.0 / 24, 1e-12);
    const Image p_gt = greyImage(EvalScene::kPw, EvalScene::kPh, texture);
    const Image p_pred = greyImage(EvalScene::kPw, EvalScene::kPh,
                                   [](int x, int y) { return x < 4 ? 0 : texture(x, y) + 6; });
    EXPECT_NEAR(p["psnr"].get<double>(), psnr8(p_pred, p_gt), 1e-9);
    EXPECT_NEAR(p["ssim"].get<double>(), ssim8(p_pred, p_gt), 1e-12);
    EXPECT_TRUE(p["ws_psnr"].is_null());
    EXPECT_NEAR(p["depth_rel_median"].get<double>(), 0.02, 1e-6);
    EXPECT_NEAR(p["depth_rel_p95"].get<double>(), 0.02, 1e-6);
    // The same error of 6 inside and outside P's edge band.
    EXPECT_NEAR(p["psnr_edge"].get<double>(), 32.5680, 0.005);
    EXPECT_NEAR(p["psnr_smooth"].get<double>(), 32.5680, 0.005);

    // E: off by 3 everywhere: psnr = ws_psnr = 20 log10(85) = 38.5884 dB; no depth to compare.
    EXPECT_NEAR(e["psnr"].get<double>(), 38.5884, 0.005);
    EXPECT_NEAR(e["psnr_valid"].get<double>(), 38.5884, 0.005);
    EXPECT_NEAR(e["ws_psnr"].get<double>(), e["psnr"].get<double>(), 1e-9);
    EXPECT_EQ(e["hole_fraction"].get<double>(), 0.0);
    EXPECT_TRUE(e["ssim"].is_number());
    EXPECT_TRUE(e["depth_rel_median"].is_null());
    EXPECT_TRUE(e["depth_rel_p95"].is_null());
    EXPECT_FALSE(e.contains("psnr_edge"));  // no truth depth: no band
    EXPECT_FALSE(e.contains("psnr_smooth"));

    // Means over the views where a figure is defined.
    const auto& mean = report["mean"];
    EXPECT_NEAR(mean["psnr"].get<double>(), (p["psnr"].get<double>() + e["psnr"].get<double>()) / 2,
                1e-9);
    EXPECT_NEAR(mean["ssim"].get<double>(), (p["ssim"].get<double>() + e["ssim"].get<double>()) / 2,
                1e-9);
    EXPECT_EQ(mean["ws_psnr"], e["ws_psnr"]);
    EXPECT_EQ(mean["depth_rel_median"], p["depth_rel_median"]);
    EXPECT_EQ(mean["depth_rel_p95"], p["depth_rel_p95"]);
    EXPECT_EQ(mean["psnr_edge"], p["psnr_edge"]);
    for (const char* key : {"psnr", "psnr_valid", "hole_fraction", "ssim", "ws_psnr",
                            "depth_rel_median", "depth_rel_p95", "psnr_edge", "psnr_smooth"}) {
        EXPECT_TRUE(mean.contains(key)) << key;
        EXPECT_TRUE(p.contains(key)) << key;
    }

    EXPECT_NE(run.out.find("ssim"), std::string::npos);
    EXPECT_NE(run.out.find("ws_psnr"), std::string::npos);
    EXPECT_NE(run.out.find("psnr_edge"), std::string::npos);

    // The pictures, in --out only; an edge band only where the truth has depth.
    EXPECT_EQ(filesIn(pictures),
              (std::vector<std::string>{"E_error.png", "E_error_hist.csv", "E_error_hist.png",
                                        "P_edge_band.png", "P_error.png", "P_error_hist.csv",
                                        "P_error_hist.png"}));
    const StoredImage band_image = readImageFile(pictures / "P_edge_band.png");
    const std::vector<std::uint8_t> band =
        depthEdgeBand(readImageFile(scene.gt / "P_depth.exr").image);
    ASSERT_EQ(band_image.image.pixelCount(), band.size());
    for (std::size_t i = 0; i < band.size(); ++i) {
        ASSERT_EQ(band_image.image.pixels[i * band_image.image.channels] > 0.5f, bool(band[i]))
            << i;
    }
    EXPECT_FALSE(fs::exists(scene.pred / "P_error.png"));
    const StoredImage heat = readImageFile(pictures / "P_error.png");
    ASSERT_EQ(heat.image.width, EvalScene::kPw);
    ASSERT_EQ(heat.image.height, EvalScene::kPh);
    ASSERT_EQ(heat.image.channels, 3);
    const auto code = [&](int x, int y, int c) {
        return int(std::lround(heat.image.at(x, y, c) * 255));
    };
    for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(code(0, 0, c), kHeatmapHoleColor[c]);
        EXPECT_EQ(code(10, 5, c), viridis8(6.0 / kHeatmapFullScale)[c]);
    }
    const std::string csv = test::readText(pictures / "P_error_hist.csv");
    std::uint64_t total = 0, valid = 0;
    std::istringstream lines(csv);
    std::string line;
    std::getline(lines, line);
    EXPECT_EQ(line, "grey_error,pixels,valid_pixels");
    while (std::getline(lines, line)) {
        unsigned level = 0;
        unsigned long long all = 0, kept = 0;
        ASSERT_EQ(std::sscanf(line.c_str(), "%u,%llu,%llu", &level, &all, &kept), 3) << line;
        total += all, valid += kept;
        if (level == 6) {
            EXPECT_EQ(kept, 20u * 20);
        }
    }
    EXPECT_EQ(total, std::uint64_t(EvalScene::kPw * EvalScene::kPh));
    EXPECT_EQ(valid, std::uint64_t(20 * EvalScene::kPh));
    const StoredImage chart = readImageFile(pictures / "P_error_hist.png");
    EXPECT_EQ(chart.image.channels, 3);
    EXPECT_EQ(chart.bits, 8);
}

TEST(EvalCli, OutputIsDeterministicAndDefaultsToPredictionFolder) {
    const EvalScene scene;
    const test::ScratchDir out("eval-repeat");
    const std::string base = "eval " + scene.pred.path().string() + " " + scene.gt.path().string();
    const auto first =
        test::runOdibr(base + " --heatmap --histogram --json " + (out / "1.json").string());
    ASSERT_EQ(first.exit_code, 0) << first.err;
    for (const char* f : {"P_error.png", "P_error_hist.csv", "P_error_hist.png", "E_error.png"}) {
        EXPECT_TRUE(fs::exists(scene.pred / f)) << f;
    }
    const auto second =
        test::runOdibr(base + " --heatmap --histogram --json " + (out / "2.json").string() +
                       " --out " + (out / "again").string());
    ASSERT_EQ(second.exit_code, 0) << second.err;
    EXPECT_EQ(first.out, second.out);
    EXPECT_EQ(test::readText(out / "1.json"), test::readText(out / "2.json"));
    for (const std::string& f : filesIn(out / "again")) {
        EXPECT_EQ(test::readText(scene.pred / f), test::readText(out / "again" / f)) << f;
    }
}

TEST(EvalCli, MissingGroundTruthFailsBeforeWritingAnything) {
    const EvalScene scene;
    CameraList list = readCameraList(scene.pred / "cameras.json");
    list.cameras.push_back(list.cameras.front());
    list.cameras.back().camera.name = "nowhere";
    writeCameraList(scene.pred / "cameras.json", list);
    const test::ScratchDir out("eval-fail");
    const auto run =
        test::runOdibr("eval " + scene.pred.path().string() + " " + scene.gt.path().string() +
                       " --json " + (out / "eval.json").string() + " --heatmap --histogram --out " +
                       (out / "pictures").string());
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.err.find("nowhere"), std::string::npos) << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_TRUE(filesIn(out.path()).empty());
    EXPECT_FALSE(fs::exists(scene.pred / "P_error.png"));
}

TEST(EvalCli, BadViewFileFailsBeforeWritingPictures) {
    const EvalScene scene;
    // The second view's rendering has the wrong size: the first view's pictures must not appear.
    writeCodes(scene.pred / "E.png", greyImage(8, 8, texture));
    const test::ScratchDir out("eval-bad");
    const auto run =
        test::runOdibr("eval " + scene.pred.path().string() + " " + scene.gt.path().string() +
                       " --heatmap --histogram --out " + (out / "pictures").string());
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.err.find("E.png"), std::string::npos) << run.err;
    EXPECT_TRUE(filesIn(out.path()).empty());
}

TEST(EdgeBand, MarksBothSidesOfAJumpAndOfAValidityChange) {
    // Columns 0-3 at 2 m, 4-7 at 2.2 m (a 10 % jump); row 5 has no depth from column 6 on.
    const int w = 8, h = 6;
    Image depth(w, h, 1);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) depth.at(x, y) = x < 4 ? 2.0f : 2.2f;
    }
    depth.at(6, 5) = 0, depth.at(7, 5) = 0;
    const std::vector<std::uint8_t> band = depthEdgeBand(depth);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const bool step = x == 3 || x == 4;
            const bool missing = y >= 4 && x >= 5;  // 3 × 3 neighbours of the invalid pixels
            EXPECT_EQ(band[std::size_t(y) * w + x], step || missing) << x << "," << y;
        }
    }
    // A slope of 4 % per pixel (in x) is no edge.
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) depth.at(x, y) = 2.0f * std::pow(1.04f, float(x));
    }
    const std::vector<std::uint8_t> slope = depthEdgeBand(depth);
    EXPECT_EQ(std::count(slope.begin(), slope.end(), 1), 0);
}

TEST(EdgeBand, SplitsPsnrValidIntoTheBandAndTheRest) {
    const int w = 8, h = 6;
    Film film(w, h);
    View truth;
    truth.entry = entryOf("P", Projection::Perspective, w, h);
    truth.depth = Image(w, h, 1);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) truth.depth.at(x, y) = x < 4 ? 1.0f : 3.0f;
    }
    film.depth = truth.depth;
    // Errors of 10 codes in the band (columns 3 and 4), of 2 outside it.
    film.rgb = srgbDecoded(greyImage(w, h, [](int x, int) { return x == 3 || x == 4 ? 100 : 92; }));
    truth.color = srgbDecoded(greyImage(w, h, [](int, int) { return 90; }));
    film.holes[0] = 1;  // a hole outside the band: left out of psnr_smooth
    const ViewFigures v = evaluateFilm(film, truth);
    EXPECT_NEAR(v.psnr_edge, 10 * std::log10(255.0 * 255.0 / 100.0), 1e-9);
    EXPECT_NEAR(v.psnr_smooth, 10 * std::log10(255.0 * 255.0 / 4.0), 1e-9);
    truth.depth = Image();  // no truth depth: no band figures
    EXPECT_TRUE(std::isnan(evaluateFilm(film, truth).psnr_edge));
    EXPECT_TRUE(std::isnan(evaluateFilm(film, truth).psnr_smooth));
}

}  // namespace
}  // namespace odibr
