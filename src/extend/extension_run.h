#pragma once
// The steps every way of running an extension job shares (one process, a shard, MPI ranks).

#include <cstddef>
#include <filesystem>
#include <vector>

#include "job.h"
#include "odibr/render.h"
#include "odibr/renderer.h"

namespace odibr {

struct PreparedRun {
    ExtendJob job;
    ShardRange range;
    std::vector<std::size_t> pending;  // camera indices still to render, in order
    std::size_t skipped = 0;           // finished before this run
};

// Creates DIR, claims its job file, finds the share's unfinished views and removes what a
// killed run left of them.
[[nodiscard]] PreparedRun prepareRun(const ExtendOptions& options, ExtendJob job);

// Tells options.on_plan what the run will do.
void announce(const ExtendOptions& options, const PreparedRun& run);

// The render options of the job: the extension options' with the job's radius.
[[nodiscard]] RenderOptions renderOptionsOf(const ExtendOptions& options, const ExtendJob& job);
[[nodiscard]] std::vector<Camera> pendingCameras(const PreparedRun& run);

// Renders camera `index` of the job and writes its files.
void renderAndWrite(const Renderer& renderer, const ExtendJob& job, std::size_t index,
                    const std::filesystem::path& dir);

// Writes DIR/cameras.json when every view of the job is finished; returns whether it did.
bool writeIfComplete(const std::filesystem::path& dir, const ExtendJob& job);

// Runs the job across the MPI ranks mpirun started (builds with MPI only): every rank loads the
// inputs and plans the job itself, rank 0 hands out views and records them.
ExtendSummary runWithMpi(const ExtendOptions& options);

}  // namespace odibr
