#include <tbb/parallel_for.h>

#include <vector>

#include "odibr/blend.h"
#include "odibr/preprocess.h"

namespace odibr {

EdgeFixStats& EdgeFixStats::operator+=(const EdgeFixStats& other) {
    edge_pixels += other.edge_pixels;
    foreground_fixed += other.foreground_fixed;
    background_fixed += other.background_fixed;
    return *this;
}

namespace {

float distance2(const float* a, const float* b) {
    float sum = 0;
    for (int c = 0; c < 3; ++c) sum += (a[c] - b[c]) * (a[c] - b[c]);
    return sum;
}

// The pixels of one view as the edge test sees them.
struct Neighbourhood {
    const Image& color;
    const Image& depth;
    bool wraps;  // full-longitude equirectangular: columns wrap around
    float threshold;

    // Pixel index of (x, y), or -1 outside the image or without depth.
    [[nodiscard]] long valid(int x, int y) const {
        if (wraps) x = (x + depth.width) % depth.width;
        if (x < 0 || y < 0 || x >= depth.width || y >= depth.height) return -1;
        const long p = long(y) * depth.width + x;
        return depth.pixels[std::size_t(p)] > 0 ? p : -1;
    }
    [[nodiscard]] float z(long p) const { return depth.pixels[std::size_t(p)]; }
    [[nodiscard]] const float* rgb(long p) const { return &color.pixels[3 * std::size_t(p)]; }
};

// Checks pixel (x, y) against its four neighbours; writes its colour, fixed or not, to `out`.
void fixPixel(const Neighbourhood& n, int x, int y, float* out, EdgeFixStats& stats) {
    const long p = long(y) * n.depth.width + x;
    const float* own = n.color.pixels.data() + 3 * std::size_t(p);
    for (int c = 0; c < 3; ++c) out[c] = own[c];
    if (n.valid(x, y) < 0) return;
    static constexpr int kSteps[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    float sum[3] = {0, 0, 0};
    int votes = 0;
    bool edge = false, foreground = false;
    for (const auto& step : kSteps) {
        const long q = n.valid(x + step[0], y + step[1]);
        if (q < 0 || sameSurface(n.z(p), n.z(q), n.threshold)) continue;
        edge = true;
        // The pixel's own side: the next pixel away from the edge, on the same surface.
        const long r = n.valid(x - step[0], y - step[1]);
        if (r < 0 || !sameSurface(n.z(p), n.z(r), n.threshold)) continue;
        // The other side's colour from one pixel farther in where it can, since the pixel
        // right across the edge may be the mis-coloured one.
        const long beyond = n.valid(x + 2 * step[0], y + 2 * step[1]);
        const long other =
            beyond >= 0 && sameSurface(n.z(q), n.z(beyond), n.threshold) ? beyond : q;
        if (!(distance2(own, n.rgb(other)) < distance2(own, n.rgb(r)))) continue;
        // It looks like the other side: give it the background's colour.
        const bool in_front = n.z(p) < n.z(q);
        const float* background = in_front ? n.rgb(other) : n.rgb(r);
        for (int c = 0; c < 3; ++c) sum[c] += background[c];
        ++votes;
        foreground = foreground || in_front;
    }
    stats.edge_pixels += edge;
    if (votes == 0) return;
    for (int c = 0; c < 3; ++c) out[c] = sum[c] / float(votes);
    ++(foreground ? stats.foreground_fixed : stats.background_fixed);
}

}  // namespace

EdgeFixStats fixDepthEdges(View& view, const EdgeFixSettings& settings) {
    const Image original = view.color;
    const Neighbourhood n{original, view.depth, view.camera().hasFullLongitude(),
                          settings.edge_threshold};
    std::vector<EdgeFixStats> rows(std::size_t(view.depth.height));
    tbb::parallel_for(0, view.depth.height, [&](int y) {
        for (int x = 0; x < view.depth.width; ++x) {
            fixPixel(n, x, y, &view.color.at(x, y), rows[std::size_t(y)]);
        }
    });
    EdgeFixStats total;
    for (const EdgeFixStats& row : rows) total += row;
    return total;
}

EdgeFixStats fixDepthEdges(LightField& light_field, const EdgeFixSettings& settings) {
    EdgeFixStats total;
    for (View& view : light_field.views) total += fixDepthEdges(view, settings);
    return total;
}

}  // namespace odibr
