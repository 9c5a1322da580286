#include "swarm/netlab/delay_line.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using swarm::netlab::DelayLine;

constexpr long long kMs = 1'000'000;

std::vector<std::uint32_t> releasedAt(DelayLine& line, long long nowNs) {
    std::vector<std::uint32_t> ids;
    line.releaseDue(nowNs, [&](const DelayLine::Packet& p) { ids.push_back(p.id); });
    return ids;
}

TEST(DelayLine, WithoutJitterEveryPacketIsHeldExactlyTheDelayAndLeavesInArrivalOrder) {
    DelayLine line(100.0, 0.0, 1);
    EXPECT_EQ(line.hold(0, 7, 0), 100 * kMs);
    EXPECT_EQ(line.hold(1, 8, 0), 100 * kMs);
    EXPECT_EQ(line.hold(0, 9, 5 * kMs), 105 * kMs);
    EXPECT_TRUE(releasedAt(line, 99 * kMs).empty());
    EXPECT_EQ(releasedAt(line, 100 * kMs), (std::vector<std::uint32_t>{7, 8}));
    EXPECT_EQ(line.nextDueNs(), 105 * kMs);
    EXPECT_EQ(releasedAt(line, 200 * kMs), (std::vector<std::uint32_t>{9}));
    EXPECT_EQ(line.held(), 0U);
    EXPECT_FALSE(line.nextDueNs().has_value());
}

TEST(DelayLine, JitteredDelaysHaveTheConfiguredMeanAndSpreadWithinThreeSigma) {
    DelayLine line(100.0, 20.0, 42);
    constexpr int kPackets = 50'000;
    double sum = 0;
    double sumSq = 0;
    for (int i = 0; i < kPackets; ++i) {
        const double delayMs = static_cast<double>(line.hold(0, static_cast<std::uint32_t>(i), 0)) / kMs;
        ASSERT_GE(delayMs, 100.0 - 60.0 - 1e-6);
        ASSERT_LE(delayMs, 100.0 + 60.0 + 1e-6);
        sum += delayMs;
        sumSq += delayMs * delayMs;
    }
    const double mean = sum / kPackets;
    EXPECT_NEAR(mean, 100.0, 0.5);
    EXPECT_NEAR(std::sqrt(sumSq / kPackets - mean * mean), 20.0, 0.5);
    EXPECT_NEAR(line.delaySumMs() / static_cast<double>(line.packets()), mean, 1e-6);
}

TEST(DelayLine, JitterReordersPacketsAndTheyLeaveInDueOrder) {
    DelayLine line(50.0, 20.0, 3);
    for (std::uint32_t i = 0; i < 1000; ++i) {
        line.hold(0, i, static_cast<long long>(i) * kMs);
    }
    long long lastDue = 0;
    bool reordered = false;
    std::uint32_t lastId = 0;
    line.releaseAll([&](const DelayLine::Packet& p) {
        EXPECT_GE(p.dueNs, lastDue);
        reordered = reordered || p.id < lastId;
        lastDue = p.dueNs;
        lastId = p.id;
    });
    EXPECT_TRUE(reordered) << "1 ms apart with 20 ms of jitter, some packets must overtake others";
    EXPECT_EQ(line.held(), 0U);
}

}  // namespace
