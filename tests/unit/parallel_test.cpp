#include "swarm/core/parallel.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <vector>

using namespace swarm::core;

TEST(RunEach, RunsEveryJobExactlyOnceOnAnyNumberOfThreads) {
    for (const int threads : {1, 2, 3, 8}) {
        std::array<std::atomic<int>, 7> runs{};
        std::vector<std::function<void()>> jobs;
        for (auto& count : runs) {
            jobs.emplace_back([&count] { ++count; });
        }
        runEach(threads, jobs);
        for (const auto& count : runs) {
            EXPECT_EQ(count.load(), 1) << threads << " threads";
        }
    }
}

TEST(RunEach, AFreeThreadTakesTheNextJobWhileAnotherIsStillBusy) {
    // Job 0 waits for job 1 to have run. With the jobs split into fixed halves, job 1 would come after
    // job 0 on the same thread and job 0 would wait out its deadline.
    std::mutex mutex;
    std::condition_variable changed;
    bool secondRan = false;
    bool firstSawSecond = false;
    const std::vector<std::function<void()>> jobs{
        [&] {
            std::unique_lock lock(mutex);
            firstSawSecond = changed.wait_for(lock, std::chrono::seconds(20), [&] { return secondRan; });
        },
        [&] {
            const std::lock_guard lock(mutex);
            secondRan = true;
            changed.notify_all();
        },
        [] {},
        [] {},
    };
    runEach(2, jobs);
    EXPECT_TRUE(firstSawSecond);
}

TEST(RunEach, NoJobsIsNothingToDo) {
    runEach(2, std::span<const std::function<void()>>{});
}
