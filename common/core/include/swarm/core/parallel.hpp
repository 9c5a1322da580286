#pragma once
/// Work over an index range shared by a few threads. Callers make results that do not depend on the split
/// (each index writes only its own slot, sums are taken afterwards in index order), so that a run gives the
/// same bits on any number of threads.

#include <cstddef>
#include <functional>

namespace swarm::core {

/// Threads to use for `requested` (0: one per core, as the machine reports them).
int threadsFor(int requested);

/// Calls work(begin, end, worker) for contiguous ranges covering [0, count), each on its own thread
/// (worker 0 is the calling thread, so worker < threads), and returns once all have returned. Ranges are
/// of about equal size; with threads <= 1 or count < 2 it is one call on the calling thread.
void parallelFor(int threads, std::size_t count,
                 const std::function<void(std::size_t begin, std::size_t end, int worker)>& work);

}  // namespace swarm::core
