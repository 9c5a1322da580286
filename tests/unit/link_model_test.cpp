#include "swarm/core/link_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace swarm::core;

namespace {
constexpr int kSamples = 200000;
}

TEST(LinkModel, BernoulliLossOfTwentyPercentLosesTwentyPercent) {
    LinkParams p;
    p.lossProbability = 0.2;
    Link link;
    Rng rng(7, 1);
    int lost = 0;
    for (int i = 0; i < kSamples; ++i) {
        lost += link.transmit(5.0, p, rng).delivered ? 0 : 1;
    }
    EXPECT_NEAR(static_cast<double>(lost) / kSamples, 0.2, 0.02);
}

TEST(LinkModel, GilbertElliottBurstsHaveTheConfiguredMeanLengthAndShare) {
    LinkParams p;
    p.burstStart = 0.05;
    p.burstEnd = 0.25;  // mean burst of 4 beacons; Bad a share of 0.05 / (0.05 + 0.25) = 1/6 of the time
    Link link;
    Rng rng(8, 1);
    std::vector<int> bursts;
    int run = 0;
    int lost = 0;
    for (int i = 0; i < kSamples; ++i) {
        const bool delivered = link.transmit(5.0, p, rng).delivered;
        lost += delivered ? 0 : 1;
        if (!delivered) {
            ++run;
        } else if (run > 0) {
            bursts.push_back(run);
            run = 0;
        }
    }
    double mean = 0;
    for (const int b : bursts) {
        mean += b;
    }
    mean /= static_cast<double>(bursts.size());
    EXPECT_NEAR(mean, 4.0, 0.2);
    EXPECT_NEAR(static_cast<double>(lost) / kSamples, 1.0 / 6.0, 0.02);
}

TEST(LinkModel, LatencyHasTheConfiguredMeanAndSpreadAndIsBounded) {
    LinkParams p;
    p.latencyMs = 100;
    p.jitterMs = 20;
    Link link;
    Rng rng(9, 1);
    double sum = 0, sumSq = 0, low = 1e9, high = 0;
    for (int i = 0; i < kSamples; ++i) {
        const double d = link.transmit(5.0, p, rng).delayMs;
        sum += d;
        sumSq += d * d;
        low = std::min(low, d);
        high = std::max(high, d);
    }
    const double mean = sum / kSamples;
    EXPECT_NEAR(mean, 100.0, 0.5);
    EXPECT_NEAR(std::sqrt(sumSq / kSamples - mean * mean), 20.0,
                0.5);  // clipping at 3 sigma barely narrows it
    EXPECT_GE(low, 100.0 - kJitterClip * 20 - 1e-9);
    EXPECT_LE(high, 100.0 + kJitterClip * 20 + 1e-9);
}

TEST(LinkModel, ReceptionFallsWithDistanceAndIsHalfAtTheRange) {
    LinkParams p;
    p.rangeCells = 15;
    p.rangeSoftnessCells = 2;
    Rng rng(10, 1);
    const auto receivedAt = [&](double d) {
        Link link;
        int got = 0;
        for (int i = 0; i < 50000; ++i) {
            got += link.transmit(d, p, rng).delivered ? 1 : 0;
        }
        return got / 50000.0;
    };
    EXPECT_GT(receivedAt(5), 0.99);
    EXPECT_NEAR(receivedAt(15), 0.5, 0.02);
    EXPECT_LT(receivedAt(25), 0.01);
}

TEST(LinkModel, NoSettingsDeliversEverythingAtOnce) {
    const LinkParams p;
    EXPECT_FALSE(p.any());
    Link link;
    Rng rng(11, 1);
    for (int i = 0; i < 1000; ++i) {
        const auto out = link.transmit(19.0, p, rng);
        ASSERT_TRUE(out.delivered);
        ASSERT_EQ(out.delayMs, 0.0);
    }
}

TEST(Partition, CutsOnlyLinksAcrossTheGroupAndOnlyWhileActive) {
    const Partition p{10, 20, {1, 3}};
    EXPECT_TRUE(p.cuts(10, 1, 2));
    EXPECT_TRUE(p.cuts(19, 2, 3));   // both directions
    EXPECT_FALSE(p.cuts(15, 1, 3));  // same side
    EXPECT_FALSE(p.cuts(15, 0, 2));  // same side
    EXPECT_FALSE(p.cuts(9, 1, 2));
    EXPECT_FALSE(p.cuts(20, 1, 2));  // healed at end_tick
    EXPECT_TRUE(anyHeals({p}, 20));
    EXPECT_FALSE(anyHeals({p}, 19));
    EXPECT_TRUE(anyCuts({{0, 5, {0}}, p}, 12, 3, 4));
    EXPECT_FALSE(anyCuts({{0, 5, {0}}, p}, 12, 0, 2));
}
