// How long the monitor lets a robot go unheard: the same number of beacons before tick 0 as after.
#include "swarm/dds/beacon_deadline.hpp"

#include <gtest/gtest.h>

namespace swarm::dds {
namespace {

constexpr long long kMs = 1'000'000;

TEST(BeaconDeadline, BeforeTheRunHasTickedForADeadlineItIsAsManyAssemblyBeaconsAsTickBeacons) {
    // 1 s at 100 ms a tick is 10 beacons; before tick 0 they come every 500 ms.
    EXPECT_EQ(silenceDeadlineNs(1000 * kMs, 100 * kMs, -1), 10 * kAssemblyBeaconPeriodNs);
    EXPECT_EQ(silenceDeadlineNs(1000 * kMs, 100 * kMs, 999 * kMs), 10 * kAssemblyBeaconPeriodNs)
        << "the last assembly beacon may have come before tick 0";
    EXPECT_EQ(silenceDeadlineNs(1000 * kMs, 100 * kMs, 1000 * kMs), 1000 * kMs);
    EXPECT_EQ(silenceDeadlineNs(1000 * kMs, 100 * kMs, 3600'000 * kMs), 1000 * kMs);
}

TEST(BeaconDeadline, ItIsNeverShorterThanTheDeadlineAndAtLeastOneAssemblyBeacon) {
    EXPECT_EQ(silenceDeadlineNs(1000 * kMs, 1000 * kMs, -1), 1000 * kMs) << "one beacon a second";
    EXPECT_EQ(silenceDeadlineNs(300 * kMs, 1000 * kMs, -1), kAssemblyBeaconPeriodNs);
    EXPECT_EQ(silenceDeadlineNs(1000 * kMs, 0, -1), 1000 * kMs) << "no run control yet";
}

}  // namespace
}  // namespace swarm::dds
