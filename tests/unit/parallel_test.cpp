#include "swarm/core/parallel.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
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

TEST(ParallelFor, FewerThanTwoIndicesAreOneCallOnTheCallingThread) {
    for (const std::size_t count : {0U, 1U}) {
        std::vector<std::array<std::size_t, 2>> calls;
        std::thread::id ranOn;
        parallelFor(8, count, [&](std::size_t begin, std::size_t end, int worker) {
            calls.push_back({begin, end});
            ranOn = std::this_thread::get_id();
            EXPECT_EQ(worker, 0);
        });
        ASSERT_EQ(calls.size(), 1U) << count << " indices";
        EXPECT_EQ(calls[0], (std::array<std::size_t, 2>{0, count}));
        EXPECT_EQ(ranOn, std::this_thread::get_id());
    }
}
