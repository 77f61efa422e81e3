// An extension job across MPI ranks: rank 0 owns the folder (job file, progress, cameras.json)
// and the ranks share the views (cluster/mpi_share.h). Built only when CMake finds MPI.

#include "extension_run.h"
#include "odibr/error.h"

#ifdef ODIBR_HAVE_MPI

#include <chrono>
#include <exception>
#include <memory>

#include "cluster/mpi_share.h"
#include "cluster/progress.h"
#include "manifest.h"

namespace odibr {

bool mpiAvailable() {
    return true;
}

ExtendSummary runWithMpi(const ExtendOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    MpiSession mpi;
    const bool root = mpi.rank() == 0;

    // Every rank loads and plans; a bad input stops all of them before anything is written.
    std::shared_ptr<const LightField> inputs;
    ExtendJob job;
    std::exception_ptr failure;
    try {
        inputs = std::make_shared<const LightField>(loadLightField(options.light_field));
        job = planJob(options, *inputs);
        inputs = inputsFor(std::move(inputs), options.render);
    } catch (...) {
        failure = std::current_exception();
    }
    if (mpi.agree(failure ? 1 : 0)) {
        if (failure) std::rethrow_exception(failure);
        throw Error(options.light_field.string(), "mpirun", "", "another rank refused the job");
    }

    // Rank 0 checks the folder and finds the views left to do.
    PreparedRun run;
    try {
        if (root) run = prepareRun(options, std::move(job));
    } catch (...) {
        failure = std::current_exception();
    }
    if (mpi.fromRankZero(failure ? 1 : 0)) {
        if (failure) std::rethrow_exception(failure);
        throw Error(options.out.string(), "mpirun", "", "rank 0 refused the output folder");
    }
    if (!root) run.job = std::move(job);

    ExtendSummary summary;
    summary.report = root;
    try {
        const std::unique_ptr<Renderer> renderer =
            makeRenderer(inputs, renderOptionsOf(options, run.job), {});
        const auto render = [&](std::size_t i) {
            renderAndWrite(*renderer, run.job, i, options.out);
        };
        if (!root) {
            (void)shareOverRanks(mpi, {}, render, {});
        } else {
            announce(options, run);
            renderer->prepare(pendingCameras(run));
            Manifest manifest(options.out, run.job.fingerprint, options.shard);
            Progress progress("extend", "views", run.range.last - run.range.first, run.skipped,
                              !options.quiet);
            summary.per_rank = shareOverRanks(mpi, run.pending, render, [&](std::size_t i, int) {
                manifest.record(run.job.cameras[i].camera.name);
                progress.itemDone();
            });
            progress.finish();
            summary.cameras = run.job.cameras.size();
            summary.assigned = run.range.last - run.range.first;
            summary.skipped = run.skipped;
            summary.rendered = run.pending.size();
            summary.complete = writeIfComplete(options.out, run.job);
        }
    } catch (const std::exception& e) {
        abortAll(e);
    }
    mpi.barrier();
    summary.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return summary;
}

}  // namespace odibr

#else

namespace odibr {

bool mpiAvailable() {
    return false;
}

ExtendSummary runWithMpi(const ExtendOptions& options) {
    throw Error(options.light_field.string(), "mpirun", "", "this odibr was built without MPI");
}

}  // namespace odibr

#endif
