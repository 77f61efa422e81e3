#include "mpi_share.h"

#ifdef ODIBR_HAVE_MPI

#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <thread>

#include "odibr/error.h"

#endif

namespace odibr {

#ifdef ODIBR_HAVE_MPI

namespace {

constexpr int kTagRequest = 1;  // worker → rank 0: the item it finished (−1: none yet)
constexpr int kTagReply = 2;    // rank 0 → worker: the next item (−1: no more)

// Rank 0's queue of items and record of who did what.
class Dispatcher {
  public:
    Dispatcher(const std::vector<std::size_t>& pending,
               const std::function<void(std::size_t, int)>& finished)
        : m_pending(pending), m_finished(finished) {}

    long long next() {
        const std::lock_guard<std::mutex> lock(m_mutex);
        return m_next < m_pending.size() ? (long long)(m_pending[m_next++]) : -1;
    }
    void finished(long long item, int rank) {
        const std::lock_guard<std::mutex> lock(m_mutex);
        if (m_per_rank.size() <= std::size_t(rank)) m_per_rank.resize(std::size_t(rank) + 1);
        ++m_per_rank[std::size_t(rank)];
        if (m_finished) m_finished(std::size_t(item), rank);
    }
    [[nodiscard]] std::vector<std::size_t> perRank(int ranks) const {
        std::vector<std::size_t> counts = m_per_rank;
        counts.resize(std::size_t(ranks));
        return counts;
    }

    // Serves the workers until each has been told there is nothing left. Polls instead of
    // blocking, because a blocking receive spins a core the work needs.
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
    const std::vector<std::size_t>& m_pending;
    const std::function<void(std::size_t, int)>& m_finished;
    std::mutex m_mutex;
    std::size_t m_next = 0;
    std::vector<std::size_t> m_per_rank;
};

void work(const std::function<void(std::size_t)>& run) {
    long long done = -1, next = -1;
    while (true) {
        MPI_Send(&done, 1, MPI_LONG_LONG, 0, kTagRequest, MPI_COMM_WORLD);
        MPI_Recv(&next, 1, MPI_LONG_LONG, 0, kTagReply, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (next < 0) return;
        run(std::size_t(next));
        done = next;
    }
}

}  // namespace

MpiSession::MpiSession() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
    m_threads = provided >= MPI_THREAD_SERIALIZED;
    MPI_Comm_rank(MPI_COMM_WORLD, &m_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &m_size);
}

MpiSession::~MpiSession() {
    MPI_Finalize();
}

int MpiSession::agree(int status) const {
    int worst = 0;
    MPI_Allreduce(&status, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return worst;
}

int MpiSession::fromRankZero(int value) const {
    MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return value;
}

void MpiSession::barrier() const {
    MPI_Barrier(MPI_COMM_WORLD);
}

void abortAll(const std::exception& e) {
    std::fprintf(stderr, "odibr: error: %s\n", e.what());
    MPI_Abort(MPI_COMM_WORLD, dynamic_cast<const Error*>(&e) ? 2 : 1);
    std::abort();
}

std::vector<std::size_t> shareOverRanks(const MpiSession& mpi,
                                        const std::vector<std::size_t>& pending,
                                        const std::function<void(std::size_t)>& run,
                                        const std::function<void(std::size_t, int)>& finished) {
    if (mpi.rank() != 0) {
        work(run);
        return {};
    }
    Dispatcher dispatcher(pending, finished);
    if (mpi.threads()) {
        std::thread server([&] { dispatcher.serve(mpi.size() - 1); });
        try {
            for (long long i; (i = dispatcher.next()) >= 0;) {
                run(std::size_t(i));
                dispatcher.finished(i, 0);
            }
        } catch (const std::exception& e) {
            abortAll(e);  // the server thread cannot be left running
        }
        server.join();
    } else {
        dispatcher.serve(mpi.size() - 1);
    }
    return dispatcher.perRank(mpi.size());
}

#endif

}  // namespace odibr
