#pragma once
// Work shared across the processes mpirun started: rank 0 hands out items one at a time to
// whichever rank asks, itself included, so that fast and slow ranks finish together. The MPI
// parts exist only in builds with MPI (ODIBR_HAVE_MPI).

#include <cstddef>
#include <exception>
#include <functional>
#include <vector>

#include "odibr/shard.h"

namespace odibr {

#ifdef ODIBR_HAVE_MPI

// MPI for the lifetime of a job. Rank 0 talks to the workers from a second thread while its
// first thread works; the two never call MPI at the same time.
class MpiSession {
  public:
    MpiSession();
    ~MpiSession();
    MpiSession(const MpiSession&) = delete;
    MpiSession& operator=(const MpiSession&) = delete;

    [[nodiscard]] int rank() const { return m_rank; }
    [[nodiscard]] int size() const { return m_size; }
    [[nodiscard]] bool threads() const { return m_threads; }

    // The largest status of all ranks (0 = fine).
    [[nodiscard]] int agree(int status) const;
    [[nodiscard]] int fromRankZero(int value) const;
    void barrier() const;

  private:
    int m_rank = 0, m_size = 1;
    bool m_threads = false;
};

// Stops every rank at once when one of them fails while the others are mid-job.
[[noreturn]] void abortAll(const std::exception& e);

// Runs work(item) for every item of `pending` (rank 0's list; the workers' is ignored) on
// whichever rank asks next, in the list's order. On rank 0, finished(item, rank) is called for
// each item done, one call at a time, and the items each rank did are returned (one count per
// rank); the workers return an empty list. Without thread support rank 0 only hands out.
std::vector<std::size_t> shareOverRanks(
    const MpiSession& mpi, const std::vector<std::size_t>& pending,
    const std::function<void(std::size_t item)>& work,
    const std::function<void(std::size_t item, int rank)>& finished);

#endif

}  // namespace odibr
