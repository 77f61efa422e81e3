#include "warp/forward_warper.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "odibr/interrupt.h"
#include "warp/warp_samples.h"

namespace odibr {

namespace {

// The view is resolved in square tiles of this many pixels a side: each tile's samples are
// accumulated by one task, in cache, with no atomic operations.
constexpr int kTileSize = 32;

enum SplatClass { kNearestClass = 0, kNeighbourClass = 1 };

// floor() for the values a sample's position takes (within the view's rim, far inside int):
// truncation corrected below zero, without the library call baseline x86-64 makes.
int floorToInt(float v) {
    const int truncated = int(v);
    return truncated - (float(truncated) > v);
}

// Which view pixels a sample lands on, in which class and with what kernel weight.
class Splatter {
  public:
    Splatter(const Camera& view, Rounding rounding)
        : m_view(view), m_rounding(rounding), m_wraps(view.hasFullLongitude()) {}

    // Calls emit(x, y, kernel_weight) for every pixel of class kClass that the sample at
    // (px, py) covers (px, py within the image and its one-pixel rim): the nearest pixel, or
    // the 2 × 2 around the sample for "four"; the rest of the 2 × 2 for "hybrid"'s neighbours.
    template <SplatClass kClass, typename Emit>
    void forEachTarget(float px, float py, Emit&& emit) const {
        const int w = m_view.width, h = m_view.height;
        const auto tent = [&](int x, int y) {
            return std::max(0.0f, 1.0f - std::abs(px - (float(x) + 0.5f))) *
                   std::max(0.0f, 1.0f - std::abs(py - (float(y) + 0.5f)));
        };
        const int nx = floorToInt(px), ny = floorToInt(py);
        if (kClass == kNearestClass && m_rounding != Rounding::Four) {
            if (nx >= 0 && ny >= 0 && nx < w && ny < h) {
                emit(nx, ny, m_rounding == Rounding::Nearest ? 1.0f : tent(nx, ny));
            }
            return;
        }
        const bool block =
            kClass == kNearestClass ? m_rounding == Rounding::Four : m_rounding == Rounding::Hybrid;
        if (!block) return;
        const int x0 = floorToInt(px - 0.5f), y0 = floorToInt(py - 0.5f);
        for (int dy = 0; dy < 2; ++dy) {
            const int y = y0 + dy;
            if (y < 0 || y >= h) continue;
            for (int dx = 0; dx < 2; ++dx) {
                int x = x0 + dx;
                if (m_wraps) x = (x + w) % w;  // across the ±180° seam
                if (x < 0 || x >= w) continue;
                if (kClass == kNeighbourClass && x == nx && y == ny) continue;
                emit(x, y, tent(x0 + dx, y));
            }
        }
    }

    // Calls per_tile(tile_x, tile_y) once for every tile of tile_size² pixels that some of the
    // sample's target pixels lie in.
    template <typename PerTile>
    void forEachTile(float px, float py, int tile_size, PerTile&& per_tile) const {
        // The targets span the pixels around the sample (the nearest alone when rounding to it).
        const bool nearest = m_rounding == Rounding::Nearest;
        const int x0 = floorToInt(nearest ? px : px - 0.5f);
        const int y0 = floorToInt(nearest ? py : py - 0.5f);
        const int x1 = nearest ? x0 : floorToInt(px + 0.5f);
        const int y1 = nearest ? y0 : floorToInt(py + 0.5f);
        int tile_xs[2], tile_ys[2], nx = 0, ny = 0;
        for (const int x : {x0, x1}) {
            const int column = m_wraps ? (x + m_view.width) % m_view.width : x;
            if (column < 0 || column >= m_view.width) continue;
            const int tile = column / tile_size;
            if (nx == 0 || tile_xs[0] != tile) tile_xs[nx++] = tile;
        }
        for (const int y : {y0, y1}) {
            if (y < 0 || y >= m_view.height) continue;
            const int tile = y / tile_size;
            if (ny == 0 || tile_ys[0] != tile) tile_ys[ny++] = tile;
        }
        for (int j = 0; j < ny; ++j) {
            for (int i = 0; i < nx; ++i) per_tile(tile_xs[i], tile_ys[j]);
        }
    }

  private:
    const Camera& m_view;
    Rounding m_rounding;
    bool m_wraps;  // a full panorama: columns wrap across the ±180° seam
};

// The samples of some rows of one input, ordered by the view tiles they land on (a sample
// whose splat crosses a tile border is in each tile it reaches).
struct SampleChunk {
    int source;
    int y0, y1;
    std::vector<WarpSample>* samples;
    std::vector<std::uint32_t> offsets;  // tile t's samples: [offsets[t], offsets[t + 1])
};

// What the samples landing on one view pixel add up to, per splat class.
struct PixelSums {
    double weight, rgb[3], depth_ratio, flag;  // depth relative to the pixel's nearest splat
};

// What the chunks and tiles of one view share.
struct TileJob {
    const Camera& view;
    const Splatter& splatter;
    const std::vector<SourceWarp>& sources;
    std::vector<SampleChunk>& chunks;
    int tiles_x;
    int band_begin, band_end;  // the tile rows warped now
    float zband;
    bool has_flags;
    Film& film;

    [[nodiscard]] int tiles() const {
        return tiles_x * ((view.height + kTileSize - 1) / kTileSize);
    }
};

// The samples of a chunk's rows, ordered by tile.
void binChunk(const TileJob& job, SampleChunk& chunk) {
    thread_local std::vector<WarpSample> raw;
    thread_local std::vector<int> tile_ids;
    thread_local std::vector<std::uint8_t> tile_counts;
    raw.clear(), tile_ids.clear(), tile_counts.clear();
    const SourceWarp& source = job.sources[chunk.source];
    for (int y = chunk.y0; y < chunk.y1; ++y) source.appendRow(y, raw);
    const int tiles = job.tiles();
    chunk.offsets.assign(std::size_t(tiles) + 1, 0);
    for (const WarpSample& sample : raw) {
        const std::size_t first = tile_ids.size();
        job.splatter.forEachTile(sample.x, sample.y, kTileSize, [&](int tile_x, int tile_y) {
            if (tile_y < job.band_begin || tile_y >= job.band_end) return;
            const int tile = tile_y * job.tiles_x + tile_x;
            tile_ids.push_back(tile);
            ++chunk.offsets[std::size_t(tile) + 1];
        });
        tile_counts.push_back(std::uint8_t(tile_ids.size() - first));
    }
    for (int t = 0; t < tiles; ++t) chunk.offsets[t + 1] += chunk.offsets[t];
    std::vector<WarpSample>& samples = *chunk.samples;
    samples.resize(chunk.offsets[tiles]);
    std::vector<std::uint32_t> next(chunk.offsets.begin(), chunk.offsets.end() - 1);
    std::size_t id = 0;
    for (std::size_t i = 0; i < raw.size(); ++i) {
        for (int k = 0; k < tile_counts[i]; ++k) samples[next[tile_ids[id++]]++] = raw[i];
    }
}

// One tile [x0, x1) × [y0, y1) of the view, and per splat class the nearest depth landing on each
// of its pixels (front) and the sums of what lies within the z-band behind it.
struct TileSplats {
    int x0, y0, x1, y1;
    std::vector<float> front[2];
    std::vector<PixelSums> sums[2];

    void reset(int tx0, int ty0, int tx1, int ty1) {
        x0 = tx0, y0 = ty0, x1 = tx1, y1 = ty1;
        const std::size_t area = std::size_t(x1 - x0) * std::size_t(y1 - y0);
        for (int c = 0; c < 2; ++c) {
            front[c].assign(area, std::numeric_limits<float>::infinity());
            sums[c].assign(area, PixelSums{});
        }
    }
    // The tile's index of view pixel (x, y), or −1 outside the tile.
    [[nodiscard]] std::ptrdiff_t indexOf(int x, int y) const {
        if (x < x0 || x >= x1 || y < y0 || y >= y1) return -1;
        return std::ptrdiff_t(y - y0) * (x1 - x0) + (x - x0);
    }
};

// The nearest depth of each class on the tile's pixels.
void findFronts(const TileJob& job, int t, TileSplats& tile) {
    for (const SampleChunk& chunk : job.chunks) {
        for (std::uint32_t i = chunk.offsets[t]; i < chunk.offsets[t + 1]; ++i) {
            const WarpSample& s = (*chunk.samples)[i];
            const auto nearer = [&](std::vector<float>& front) {
                return [&](int x, int y, float) {
                    const std::ptrdiff_t p = tile.indexOf(x, y);
                    if (p >= 0) front[p] = std::min(front[p], s.depth);
                };
            };
            job.splatter.forEachTarget<kNearestClass>(s.x, s.y, nearer(tile.front[0]));
            job.splatter.forEachTarget<kNeighbourClass>(s.x, s.y, nearer(tile.front[1]));
        }
    }
}

// The sums of the splats within the z-band of their class's front on the tile's pixels, in chunk
// order (so the same for any thread count): of the nearest class on the pixels nearest(p)
// accepts, of the neighbour class on those neighbour(p) accepts.
template <typename NearestWanted, typename NeighbourWanted>
void sumSplats(const TileJob& job, int t, TileSplats& tile, NearestWanted&& nearest_wanted,
               NeighbourWanted&& neighbour_wanted) {
    for (const SampleChunk& chunk : job.chunks) {
        const View& input = job.sources[chunk.source].input();
        const float* colour = input.color.pixels.data();
        const float* flag = input.flag.empty() ? nullptr : input.flag.pixels.data();
        for (std::uint32_t i = chunk.offsets[t]; i < chunk.offsets[t + 1]; ++i) {
            const WarpSample& s = (*chunk.samples)[i];
            const float* rgb = colour + 3 * std::size_t(s.pixel);
            const double sample_flag = flag ? flag[s.pixel] : 0.0f;
            const auto add = [&](int splat_class, const auto& wanted) {
                return [&, splat_class](int x, int y, float kernel) {
                    const std::ptrdiff_t p = tile.indexOf(x, y);
                    if (p < 0 || !wanted(p)) return;
                    const float nearest = tile.front[splat_class][p];
                    if (!withinZBand(s.depth, nearest, job.zband)) return;
                    const double w = double(s.weight * kernel);
                    PixelSums& sum = tile.sums[splat_class][p];
                    sum.weight += w;
                    for (int k = 0; k < 3; ++k) sum.rgb[k] += w * rgb[k];
                    // Depth relative to the pixel's nearest splat (a ratio within the z-band, at
                    // least 1): the sum keeps its precision whatever the depth.
                    sum.depth_ratio += w * (double(s.depth) / double(nearest));
                    sum.flag += w * sample_flag;
                };
            };
            job.splatter.forEachTarget<kNearestClass>(s.x, s.y, add(kNearestClass, nearest_wanted));
            job.splatter.forEachTarget<kNeighbourClass>(s.x, s.y,
                                                        add(kNeighbourClass, neighbour_wanted));
        }
    }
}

// Tile t of the view: the nearest splats' blend where one is kept, else the neighbours' (hybrid
// rounding). The neighbours are summed only on the pixels that need them.
void resolveTile(const TileJob& job, int t) {
    const Camera& view = job.view;
    const int x0 = (t % job.tiles_x) * kTileSize, y0 = (t / job.tiles_x) * kTileSize;
    thread_local TileSplats tile;
    tile.reset(x0, y0, std::min(x0 + kTileSize, view.width), std::min(y0 + kTileSize, view.height));
    findFronts(job, t, tile);
    const std::vector<float>& nearest_front = tile.front[kNearestClass];
    const std::vector<PixelSums>& nearest_sums = tile.sums[kNearestClass];
    const auto all = [](std::ptrdiff_t) { return true; };
    const auto none = [](std::ptrdiff_t) { return false; };
    sumSplats(job, t, tile, all, [&](std::ptrdiff_t p) { return std::isinf(nearest_front[p]); });
    // Where the nearest splats that landed weigh nothing (a footprint ratio whose fourth power
    // vanishes in float), the neighbours fill in after all.
    const auto landed_weightless = [&](std::ptrdiff_t p) {
        return !std::isinf(nearest_front[p]) && !(nearest_sums[p].weight > 0);
    };
    bool any_weightless = false;
    for (std::size_t p = 0; p < nearest_sums.size() && !any_weightless; ++p) {
        any_weightless = landed_weightless(std::ptrdiff_t(p));
    }
    if (any_weightless) sumSplats(job, t, tile, none, landed_weightless);
    Film& film = job.film;
    for (int y = tile.y0; y < tile.y1; ++y) {
        for (int x = tile.x0; x < tile.x1; ++x) {
            const std::size_t p = std::size_t(y) * view.width + x;
            const std::ptrdiff_t q = tile.indexOf(x, y);
            const int kept = nearest_sums[q].weight > 0 ? kNearestClass : kNeighbourClass;
            const PixelSums& sum = tile.sums[kept][q];
            if (!(sum.weight > 0)) {
                film.holes[p] = 1;
                continue;
            }
            const double inv = 1.0 / sum.weight;
            for (int k = 0; k < 3; ++k) film.rgb.pixels[3 * p + k] = float(sum.rgb[k] * inv);
            film.depth.pixels[p] = float(sum.depth_ratio * inv * double(tile.front[kept][q]));
            film.weight.pixels[p] = float(sum.weight);
            if (job.has_flags) film.flag.pixels[p] = float(sum.flag * inv);
        }
    }
}

}  // namespace

ForwardWarper::ForwardWarper(std::shared_ptr<const LightField> light_field, BlendSettings blend,
                             Rounding rounding, std::size_t max_sample_bytes)
    : m_light_field(std::move(light_field)),
      m_cameras(m_light_field->cameras()),
      m_blend(blend),
      m_rounding(rounding),
      m_max_sample_bytes(std::max<std::size_t>(1, max_sample_bytes)) {}

Film ForwardWarper::render(const Camera& view) const {
    std::vector<int> active = camerasWithinWindow(viewCone(view), m_cameras, m_blend.window.radius);
    // In name order: the sums then do not depend on the order of the inputs.
    std::sort(active.begin(), active.end(), [&](int a, int b) {
        return m_cameras[a].name != m_cameras[b].name ? m_cameras[a].name < m_cameras[b].name
                                                      : a < b;
    });
    std::vector<SourceWarp> sources;
    sources.reserve(active.size());
    std::size_t total_rows = 0;
    for (const int i : active) {
        sources.emplace_back(m_light_field->views[i], view, m_blend.window);
        total_rows += std::size_t(m_cameras[i].height);
    }
    const Splatter splatter(view, m_rounding);
    const int tiles_x = (view.width + kTileSize - 1) / kTileSize;
    const int tiles_y = (view.height + kTileSize - 1) / kTileSize;

    // Rows in chunks of a few hundred per view: the unit of parallel work, few enough that
    // every tile can look up its share of each.
    const int rows_per_chunk = int(std::max<std::size_t>(4, (total_rows + 511) / 512));
    std::vector<SampleChunk> chunks;
    for (int s = 0; s < int(sources.size()); ++s) {
        const int height = sources[s].input().camera().height;
        for (int y = 0; y < height; y += rows_per_chunk) {
            chunks.push_back({s, y, std::min(y + rows_per_chunk, height), nullptr, {}});
        }
    }
    std::vector<std::vector<WarpSample>> buffers;
    {
        const std::lock_guard<std::mutex> lock(m_buffers_mutex);
        buffers.swap(m_buffers);
    }
    buffers.resize(chunks.size());
    for (std::size_t c = 0; c < chunks.size(); ++c) chunks[c].samples = &buffers[c];

    Film film(view.width, view.height);
    const bool has_flags = std::any_of(sources.begin(), sources.end(),
                                       [](const SourceWarp& s) { return !s.input().flag.empty(); });
    if (has_flags) film.flag = Image(view.width, view.height, 1);
    // Nearly every sample carrying weight lands in one tile (a few in two); at most all do.
    std::size_t valid_pixels = 0;
    for (const SourceWarp& source : sources) {
        const View& input = source.input();
        valid_pixels += input.depth.pixelCount() -
                        std::min(input.depth.pixelCount(), std::size_t(input.invalid_depth));
    }
    const std::size_t sample_bytes = valid_pixels * sizeof(WarpSample) * 5 / 4;
    const int bands = int(std::clamp<std::size_t>(
        (sample_bytes + m_max_sample_bytes - 1) / m_max_sample_bytes, 1, std::size_t(tiles_y)));
    for (int band = 0; band < bands; ++band) {
        const int band_begin = band * tiles_y / bands, band_end = (band + 1) * tiles_y / bands;
        const TileJob job{view,       splatter, sources,       chunks,    tiles_x,
                          band_begin, band_end, m_blend.zband, has_flags, film};
        tbb::parallel_for(std::size_t(0), chunks.size(), [&](std::size_t c) {
            throwIfInterrupted();  // an exception cancels the remaining chunks
            binChunk(job, chunks[c]);
        });
        tbb::parallel_for(band_begin * tiles_x, band_end * tiles_x, [&](int t) {
            throwIfInterrupted();
            resolveTile(job, t);
        });
    }
    const std::lock_guard<std::mutex> lock(m_buffers_mutex);
    if (m_buffers.empty()) m_buffers.swap(buffers);
    return film;
}

}  // namespace odibr
