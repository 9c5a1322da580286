#pragma once
/// Work over an index range shared by a few threads. Callers make results that do not depend on the split
/// (each index writes only its own slot, sums are taken afterwards in index order), so that a run gives the
/// same bits on any number of threads.

#include <cstddef>
#include <functional>
#include <span>

namespace swarm::core {

/// Threads to use for `requested` (0: one per core, as the machine reports them).
int threadsFor(int requested);

/// Calls work(begin, end, worker) for contiguous ranges covering [0, count), each on its own thread
/// (worker 0 is the calling thread, so worker < threads), and returns once all have returned. Ranges are
/// of about equal size; with threads <= 1 or count < 2 it is one call on the calling thread.
void parallelFor(int threads, std::size_t count,
                 const std::function<void(std::size_t begin, std::size_t end, int worker)>& work);

/// Runs each of `jobs` once on up to `threads` threads (the calling thread one of them), each thread taking
/// the next job not yet taken, in order; returns once all have returned. For a few jobs of unequal length,
/// where parallelFor's equal ranges would leave a thread idle: put the longest first.
void runEach(int threads, std::span<const std::function<void()>> jobs);

}  // namespace swarm::core
