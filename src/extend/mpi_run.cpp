// An extension job across MPI ranks: rank 0 owns the folder (job file, progress, cameras.json)
// and hands out views one at a time to whichever rank asks, itself included, so that fast and
// slow ranks finish together. Built only when CMake finds MPI.

#include "extension_run.h"
#include "odibr/error.h"

#ifdef ODIBR_HAVE_MPI

#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#include "manifest.h"
#include "progress.h"

namespace odibr {

namespace {

constexpr int kTagRequest = 1;  // worker → rank 0: the view it finished (−1: none yet)
constexpr int kTagReply = 2;    // rank 0 → worker: the next view (−1: no more)

// MPI for the lifetime of a job. Rank 0 talks to the workers from a second thread while its
// first thread renders; the two never call MPI at the same time.
class MpiSession {
  public:
    MpiSession() {
        int provided = 0;
        MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
        m_threads = provided >= MPI_THREAD_SERIALIZED;
        MPI_Comm_rank(MPI_COMM_WORLD, &m_rank);
        MPI_Comm_size(MPI_COMM_WORLD, &m_size);
    }
    ~MpiSession() { MPI_Finalize(); }
    MpiSession(const MpiSession&) = delete;
    MpiSession& operator=(const MpiSession&) = delete;

    [[nodiscard]] int rank() const { return m_rank; }
    [[nodiscard]] int size() const { return m_size; }
    [[nodiscard]] bool threads() const { return m_threads; }

    // The largest status of all ranks (0 = fine).
    [[nodiscard]] int agree(int status) const {
        int worst = 0;
        MPI_Allreduce(&status, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
        return worst;
    }
    [[nodiscard]] int fromRankZero(int value) const {
        MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
        return value;
    }

  private:
    int m_rank = 0, m_size = 1;
    bool m_threads = false;
};

// Stops every rank at once when one of them fails while the others are mid-job.
[[noreturn]] void abortAll(const std::exception& e) {
    std::fprintf(stderr, "odibr: error: %s\n", e.what());
    MPI_Abort(MPI_COMM_WORLD, dynamic_cast<const Error*>(&e) ? 2 : 1);
    std::abort();
}

// Rank 0's shared state: the queue of views and the record of finished ones.
class Dispatcher {
  public:
    Dispatcher(const PreparedRun& run, Manifest& manifest, Progress& progress)
        : m_run(run), m_manifest(manifest), m_progress(progress) {}

    long long next() {
        const std::lock_guard<std::mutex> lock(m_mutex);
        return m_next < m_run.pending.size() ? (long long)(m_run.pending[m_next++]) : -1;
    }
    void finished(long long index, int rank) {
        const std::lock_guard<std::mutex> lock(m_mutex);
        if (m_per_rank.size() <= std::size_t(rank)) m_per_rank.resize(std::size_t(rank) + 1);
        ++m_per_rank[std::size_t(rank)];
        m_manifest.record(m_run.job.cameras[std::size_t(index)].camera.name);
        m_progress.viewDone();
    }

    // Serves the workers until each has been told there is nothing left. Polls instead of
    // blocking, because a blocking receive spins a core the renderer needs.
    [[nodiscard]] std::vector<std::size_t> perRank(int ranks) const {
        std::vector<std::size_t> counts = m_per_rank;
        counts.resize(std::size_t(ranks));
        return counts;
    }

    void serve(int workers) {
        while (workers > 0) {
            long long done = -1;
            MPI_Request request;
            MPI_Irecv(&done, 1, MPI_LONG_LONG, MPI_ANY_SOURCE, kTagRequest, MPI_COMM_WORLD,
                      &request);
            int arrived = 0;
            MPI_Status status;
            while (MPI_Test(&request, &arrived, &status), !arrived) {
                std::this_thread::sleep_for(std::chrono::milliseconds(2));
            }
            if (done >= 0) finished(done, status.MPI_SOURCE);
            long long reply = next();
            MPI_Send(&reply, 1, MPI_LONG_LONG, status.MPI_SOURCE, kTagReply, MPI_COMM_WORLD);
            if (reply < 0) --workers;
        }
    }

  private:
    const PreparedRun& m_run;
    Manifest& m_manifest;
    Progress& m_progress;
    std::mutex m_mutex;
    std::size_t m_next = 0;
    std::vector<std::size_t> m_per_rank;
};

void work(const Renderer& renderer, const ExtendJob& job, const std::filesystem::path& dir) {
    long long done = -1, next = -1;
    while (true) {
        MPI_Send(&done, 1, MPI_LONG_LONG, 0, kTagRequest, MPI_COMM_WORLD);
        MPI_Recv(&next, 1, MPI_LONG_LONG, 0, kTagReply, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (next < 0) return;
        renderAndWrite(renderer, job, std::size_t(next), dir);
        done = next;
    }
}

}  // namespace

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
        if (!root) {
            work(*renderer, run.job, options.out);
        } else {
            announce(options, run);
            renderer->prepare(pendingCameras(run));
            Manifest manifest(options.out, run.job.fingerprint, options.shard);
            Progress progress(run.range.last - run.range.first, run.skipped, !options.quiet);
            Dispatcher dispatcher(run, manifest, progress);
            if (mpi.threads()) {
                std::thread server([&] { dispatcher.serve(mpi.size() - 1); });
                for (long long i; (i = dispatcher.next()) >= 0;) {
                    renderAndWrite(*renderer, run.job, std::size_t(i), options.out);
                    dispatcher.finished(i, 0);
                }
                server.join();
            } else {
                dispatcher.serve(mpi.size() - 1);  // without thread support rank 0 only serves
            }
            progress.finish();
            summary.cameras = run.job.cameras.size();
            summary.assigned = run.range.last - run.range.first;
            summary.skipped = run.skipped;
            summary.rendered = run.pending.size();
            summary.complete = writeIfComplete(options.out, run.job);
            summary.per_rank = dispatcher.perRank(mpi.size());
        }
    } catch (const std::exception& e) {
        abortAll(e);
    }
    MPI_Barrier(MPI_COMM_WORLD);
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
