#pragma once
// `odibr render` in parts, for clusters: every tile of every frame of every view is one part,
// rendered by whichever process has it (a shard of a Slurm job array, an MPI rank) and
// assembled by a merge into exactly the files one process writes (render.h).
//
// Output folder DIR while the job runs:
//   render-job.json        what the job renders: the views, frames, tiles, poses, the inputs'
//                          fingerprint and every setting that shapes the pixels
//   parts/<Name>[_f0000][_r0c0].exr   one part: its tile of the view's film (colour, depth,
//                          weight, holes, flag) as float channels, before hole filling
// Every part appears complete or not at all, so a killed process loses only the parts it was
// rendering, and a rerun of the same command skips the finished ones. The merge writes the
// views, cameras.json and report.json as one process would (holes filled then, on the whole
// view), and removes parts/.
//
// Parts are numbered frame by frame, view by view within a frame and tile by tile (row-major)
// within a view; a shard renders a contiguous range of them, so that it loads few frames.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "odibr/render.h"
#include "odibr/shard.h"

namespace odibr {

struct RenderJob {
    FolderRender folder;  // its on_setup, on_view and on_frame are not called
    Tiling tiles;
    Shard shard;
    bool quiet = false;  // no progress line (parts done, parts per minute, time left)
};

struct RenderJobSummary {
    std::size_t parts = 0;              // of the whole job
    std::size_t assigned = 0;           // in this process's share
    std::size_t skipped = 0;            // finished before this run
    std::size_t rendered = 0;           // by this process (all ranks under MPI)
    bool merged = false;                // the views are written (by this run or an earlier one)
    bool report = true;                 // this process speaks for the job (rank 0 under MPI)
    std::vector<std::size_t> per_rank;  // parts each MPI rank rendered (empty without MPI)
    double seconds = 0;
};

// Plans the job, checks DIR against an earlier run of it, renders the parts of this process's
// share that are not finished and, when the process renders the whole job (no shard, or MPI
// rank 0), merges. Under MPI (builds with it, started by mpirun) the ranks share the parts
// dynamically. Bad input or a DIR of a different job: odibr::Error before any part is
// rendered.
RenderJobSummary runRenderJob(const RenderJob& job, const RenderOptions& options);

// Writes the views of the job in DIR from its parts (see above); throws odibr::Error naming
// how many parts are missing and the first of them. Returns the number of views × frames.
std::size_t mergeRenderJob(const std::filesystem::path& dir);

}  // namespace odibr
