#pragma once
// Which part of a job a process renders, for clusters that start one process per part (Slurm
// job arrays, or by hand): shard `index` (1-based) of `count` contiguous chunks of the job's
// items, so that each process needs the inputs of one region (of the volume, of the frames)
// and loads them once.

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

// The processes mpirun started (Open MPI, MPICH or PMIx), or 1 when not started by it.
[[nodiscard]] int launchedRanks();

}  // namespace odibr
