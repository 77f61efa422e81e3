// The grey-level absolute-error histogram, its CSV and its bar chart.

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "metrics/image_pair.h"
#include "odibr/metrics.h"

namespace odibr {
namespace {

using Rgb = std::array<std::uint8_t, 3>;

constexpr Rgb kBackground = {255, 255, 255};
constexpr Rgb kInk = {0, 0, 0};
constexpr Rgb kValidBar = {31, 119, 180};
constexpr Rgb kHoleBar = kHeatmapHoleColor;

// 3×5 digits, one row of three bits (most significant = left) per entry.
constexpr std::uint8_t kDigits[10][5] = {
    {7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1},
    {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7}};
constexpr int kGlyphScale = 2;
constexpr int kGlyphAdvance = 4 * kGlyphScale;  // glyph plus one blank column
constexpr int kGlyphHeight = 5 * kGlyphScale;

constexpr int kBarWidth = 2;
constexpr int kPlotWidth = 256 * kBarWidth;
constexpr int kPlotHeight = 200;
constexpr int kTop = 12, kRight = 16;
constexpr int kTickLength = 4;
constexpr int kBottom = kTickLength + 3 + kGlyphHeight + 6;

class Canvas {
  public:
    Canvas(int w, int h) : m_image(w, h, 3) { fill(0, 0, w, h, kBackground); }

    void set(int x, int y, const Rgb& c) {
        if (x < 0 || y < 0 || x >= m_image.width || y >= m_image.height) return;
        for (int k = 0; k < 3; ++k) m_image.at(x, y, k) = float(c[k]) / 255.0f;
    }
    void fill(int x0, int y0, int w, int h, const Rgb& c) {
        for (int y = y0; y < y0 + h; ++y) {
            for (int x = x0; x < x0 + w; ++x) set(x, y, c);
        }
    }
    [[nodiscard]] static int textWidth(const std::string& digits) {
        return int(digits.size()) * kGlyphAdvance - kGlyphScale;
    }
    void text(int x0, int y0, const std::string& digits) {
        for (std::size_t n = 0; n < digits.size(); ++n) {
            const int d = digits[n] - '0';
            for (int r = 0; r < 5; ++r) {
                for (int c = 0; c < 3; ++c) {
                    if (kDigits[d][r] & (4 >> c)) {
                        fill(x0 + int(n) * kGlyphAdvance + c * kGlyphScale, y0 + r * kGlyphScale,
                             kGlyphScale, kGlyphScale, kInk);
                    }
                }
            }
        }
    }
    Image take() { return std::move(m_image); }

  private:
    Image m_image;
};

int barHeight(std::uint64_t count, std::uint64_t max_count) {
    if (count == 0 || max_count == 0) return 0;
    // A bar for every non-zero count, however small, so that the tail stays visible.
    const double h = std::round(double(count) * kPlotHeight / double(max_count));
    return std::clamp(int(h), 1, kPlotHeight);
}

}  // namespace

ErrorHistogram errorHistogram8(const Image& prediction, const Image& reference,
                               const std::vector<std::uint8_t>& holes) {
    metrics_detail::requireSamePixels("errorHistogram8", prediction, reference, 1, holes);
    const Luma8 a = luma8(prediction), b = luma8(reference);
    ErrorHistogram histogram;
    for (std::size_t p = 0; p < a.values.size(); ++p) {
        const int e = std::abs(int(a.values[p]) - int(b.values[p]));
        ++histogram.pixels[std::size_t(e)];
        if (holes.empty() || !holes[p]) ++histogram.valid_pixels[std::size_t(e)];
    }
    return histogram;
}

std::string errorHistogramCsv(const ErrorHistogram& histogram) {
    std::string csv = "grey_error,pixels,valid_pixels\n";
    for (std::size_t e = 0; e < 256; ++e) {
        csv += std::to_string(e) + "," + std::to_string(histogram.pixels[e]) + "," +
               std::to_string(histogram.valid_pixels[e]) + "\n";
    }
    return csv;
}

Image errorHistogramChart(const ErrorHistogram& histogram) {
    const std::uint64_t max_count =
        *std::max_element(histogram.pixels.begin(), histogram.pixels.end());
    const std::string max_label = std::to_string(max_count);
    const int left = 8 + Canvas::textWidth(max_label) + 6;
    const int base = kTop + kPlotHeight;  // the row of the horizontal axis
    Canvas canvas(left + kPlotWidth + kRight, base + 1 + kBottom);

    for (int e = 0; e < 256; ++e) {
        const int total = barHeight(histogram.pixels[std::size_t(e)], max_count);
        const int valid =
            std::min(total, barHeight(histogram.valid_pixels[std::size_t(e)], max_count));
        const int x = left + e * kBarWidth;
        canvas.fill(x, base - valid, kBarWidth, valid, kValidBar);
        canvas.fill(x, base - total, kBarWidth, total - valid, kHoleBar);
    }

    // Axes, ticks every 32 grey levels (and at 255), labels.
    canvas.fill(left - 1, base, kPlotWidth + 1, 1, kInk);
    canvas.fill(left - 1, kTop, 1, kPlotHeight + 1, kInk);
    for (int e = 0; e <= 256; e += 32) {
        const int level = std::min(e, 255);
        const int x = left + level * kBarWidth;
        canvas.fill(x, base + 1, 1, kTickLength, kInk);
        if (level % 64 == 0 || level == 255) {
            const std::string label = std::to_string(level);
            canvas.text(x - Canvas::textWidth(label) / 2, base + 1 + kTickLength + 3, label);
        }
    }
    canvas.fill(left - 1 - kTickLength, kTop, kTickLength, 1, kInk);
    canvas.text(left - 1 - kTickLength - 2 - Canvas::textWidth(max_label), kTop - kGlyphHeight / 2,
                max_label);
    canvas.text(left - 1 - kTickLength - 2 - Canvas::textWidth("0"), base - kGlyphHeight / 2, "0");
    return canvas.take();
}

}  // namespace odibr
