#pragma once
// How a job is split for clusters that start one process per part (Slurm job arrays, or by
// hand): shard `index` (1-based) of `count` contiguous chunks of the job's items, so that each
// process needs the inputs of one region (of the volume, of the frames) and loads them once;
// and, where one view is too large for one machine, the view cut into tiles.

#include <cstddef>
#include <string>

namespace odibr {

struct Shard {
    int index = 1, count = 1;
    [[nodiscard]] bool whole() const { return count == 1; }
};
// "I/N", or "auto": SLURM_ARRAY_TASK_ID (counted from SLURM_ARRAY_TASK_MIN, default 0) of
// SLURM_ARRAY_TASK_COUNT; "" is the whole job.
[[nodiscard]] Shard parseShard(const std::string& text, const std::string& field = "--shard");

// Items [first, last) of a shard.
struct ShardRange {
    std::size_t first = 0, last = 0;
};
[[nodiscard]] ShardRange shardRange(const Shard& shard, std::size_t items);

// How each view is cut: rows × columns of tiles, as even as whole pixels allow.
struct Tiling {
    int rows = 1, cols = 1;
    [[nodiscard]] bool whole() const { return rows == 1 && cols == 1; }
    [[nodiscard]] int count() const { return rows * cols; }
};
// "RxC" (1 to 64 each); "" is 1x1.
[[nodiscard]] Tiling parseTiling(const std::string& text, const std::string& field = "--tiles");

// Pixels [x0, x1) × [y0, y1).
struct PixelRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    [[nodiscard]] int width() const { return x1 - x0; }
    [[nodiscard]] int height() const { return y1 - y0; }
};
// Tile `tile` (row-major) of a width × height view; refuses a tiling with more rows or columns
// than the view has pixels.
[[nodiscard]] PixelRect tileRect(const Tiling& tiling, int width, int height, int tile);

// The processes mpirun started (Open MPI, MPICH or PMIx), or 1 when not started by it.
[[nodiscard]] int launchedRanks();

}  // namespace odibr
