#include "swarm/core/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace swarm::core {

int threadsFor(int requested) {
    return requested > 0 ? requested : static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
}

void parallelFor(int threads, std::size_t count,
                 const std::function<void(std::size_t begin, std::size_t end, int worker)>& work) {
    const std::size_t parts = std::min<std::size_t>(std::max(1, threads), std::max<std::size_t>(1, count));
    if (parts <= 1) {
        work(0, count, 0);
        return;
    }
    // Threads are made per call: a call does milliseconds of work, and a thread costs tens of microseconds.
    std::vector<std::jthread> helpers;
    helpers.reserve(parts - 1);
    for (std::size_t part = 1; part < parts; ++part) {
        helpers.emplace_back(
            [&, part] { work(part * count / parts, (part + 1) * count / parts, static_cast<int>(part)); });
    }
    work(0, count / parts, 0);
}

void runEach(int threads, std::span<const std::function<void()>> jobs) {
    std::atomic<std::size_t> next{0};
    parallelFor(threads, jobs.size(), [&](std::size_t, std::size_t, int) {
        for (std::size_t k = next++; k < jobs.size(); k = next++) {
            jobs[k]();
        }
    });
}

}  // namespace swarm::core
