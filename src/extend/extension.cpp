// Running an extension job in one process (the whole job or one shard of it), and merging.

#include <chrono>

#include "cluster/mpi_share.h"
#include "cluster/progress.h"
#include "extension_run.h"
#include "manifest.h"
#include "odibr/error.h"
#include "odibr/interrupt.h"

namespace odibr {

namespace fs = std::filesystem;

namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

ExtendSummary runHere(const ExtendOptions& options, std::shared_ptr<const LightField> inputs,
                      ExtendJob job) {
    const auto start = std::chrono::steady_clock::now();
    PreparedRun run = prepareRun(options, std::move(job));
    announce(options, run);
    Manifest manifest(options.out, run.job.fingerprint, options.shard);
    const std::unique_ptr<Renderer> renderer =
        makeRenderer(std::move(inputs), renderOptionsOf(options, run.job), {});
    renderer->prepare(pendingCameras(run));
    Progress progress("extend", "views", run.range.last - run.range.first, run.skipped,
                      !options.quiet);
    for (const std::size_t index : run.pending) {
        // The manifest lists every view finished so far: a rerun resumes from it.
        throwIfInterrupted();
        renderAndWrite(*renderer, run.job, index, options.out);
        manifest.record(run.job.cameras[index].camera.name);
        progress.itemDone();
    }
    progress.finish();
    ExtendSummary summary;
    summary.cameras = run.job.cameras.size();
    summary.assigned = run.range.last - run.range.first;
    summary.skipped = run.skipped;
    summary.rendered = run.pending.size();
    summary.complete = writeIfComplete(options.out, run.job);
    summary.seconds = secondsSince(start);
    return summary;
}

}  // namespace

ExtendSummary runExtension(const ExtendOptions& options) {
    if (fs::exists(options.out) && !fs::is_directory(options.out)) {
        throw Error("", "out", options.out.string(), "exists and is not a folder");
    }
    if (launchedRanks() > 1 && !mpiAvailable()) {
        throw Error("", "mpirun", std::to_string(launchedRanks()) + " ranks",
                    "this odibr was built without MPI; run one process per shard instead");
    }
    if (launchedRanks() > 1) {
        return runWithMpi(options);
    }
    auto inputs = std::make_shared<const LightField>(loadLightField(options.light_field));
    ExtendJob job = planJob(options, *inputs);
    return runHere(options, inputsFor(std::move(inputs), options.render), std::move(job));
}

std::size_t mergeExtension(const fs::path& dir) {
    const ExtendJob job = readJobFile(dir);
    const std::set<std::string> finished = finishedViews(dir, job.fingerprint, job.cameras);
    if (finished.size() != job.cameras.size()) {
        std::string first;
        for (const CameraEntry& e : job.cameras) {
            if (!finished.count(e.camera.name)) {
                first = e.camera.name;
                break;
            }
        }
        throw Error(dir.string(), "views", first,
                    std::to_string(job.cameras.size() - finished.size()) + " of " +
                        std::to_string(job.cameras.size()) +
                        " views are not finished yet (the first is named); run the missing shards");
    }
    writeIfComplete(dir, job);
    return job.cameras.size();
}

}  // namespace odibr
