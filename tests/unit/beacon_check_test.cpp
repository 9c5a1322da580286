// The beacon check that agents and the monitor apply to every beacon they take (docs/dds.md).
#include "swarm/dds/beacon_check.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace swarm::dds {
namespace {

const SenderKey kRobot{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
const SenderKey kStranger{9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9};
const Roster kRoster{{3, kRobot}, {4, kRobot}};  // one participant may have joined twice, as two robots

BeaconCheck onAHundredCellMap() { return BeaconCheck(100, 100, 0.4, 10); }  // a run of robots 0..9

TEST(BeaconCheck, BelievesABeaconOnTheMapWithAShortMoveFromItsRobotsParticipant) {
    BeaconCheck check = onAHundredCellMap();
    EXPECT_FALSE(check.check({3, 50.0, 20.5, 0.2, 0.0}, kRobot, kRoster).fault);
    EXPECT_EQ(check.rejectedTotal(), 0u);
}

TEST(BeaconCheck, RefusesNumbersThatAreNotFinite) {
    BeaconCheck check = onAHundredCellMap();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_EQ(check.check({3, nan, 20, 0, 0}, kRobot, kRoster).fault, BeaconFault::NotFinite);
    EXPECT_EQ(check.check({3, 20, inf, 0, 0}, kRobot, kRoster).fault, BeaconFault::NotFinite);
    EXPECT_EQ(check.check({3, 20, 20, nan, 0}, kRobot, kRoster).fault, BeaconFault::NotFinite);
    EXPECT_EQ(check.rejected(BeaconFault::NotFinite), 3u);
}

TEST(BeaconCheck, RefusesPositionsMoreThanACellOffTheMap) {
    BeaconCheck check = onAHundredCellMap();
    EXPECT_FALSE(check.check({3, 100.5, -0.5, 0, 0}, kRobot, kRoster).fault);
    EXPECT_EQ(check.check({3, 1e9, 20, 0, 0}, kRobot, kRoster).fault, BeaconFault::OffMap);
    EXPECT_EQ(check.check({3, 20, -1.5, 0, 0}, kRobot, kRoster).fault, BeaconFault::OffMap);
    EXPECT_EQ(check.rejected(BeaconFault::OffMap), 2u);
}

TEST(BeaconCheck, RefusesAMoveLongerThanTheRobotsCanMake) {
    BeaconCheck check = onAHundredCellMap();
    EXPECT_EQ(check.check({3, 20, 20, 30.0, 40.0}, kRobot, kRoster).fault, BeaconFault::ImplausibleMove);
}

TEST(BeaconCheck, RefusesARobotIdNeitherAssignedNorOfTheRun) {
    BeaconCheck check = onAHundredCellMap();
    EXPECT_EQ(check.check({503, 20, 20, 0, 0}, kRobot, kRoster).fault, BeaconFault::UnknownId);
    EXPECT_EQ(check.check({10, 20, 20, 0, 0}, kRobot, kRoster).fault, BeaconFault::UnknownId);
    EXPECT_EQ(check.check({12, 20, 20, 0, 0}, kRobot, Roster{{12, kRobot}}).fault, std::nullopt)
        << "a late joiner beyond the run's count, once assigned, is believed";
}

TEST(BeaconCheck, BelievesARobotOfTheRunWhoseAssignmentHasNotArrivedYet) {
    BeaconCheck check = onAHundredCellMap();
    EXPECT_FALSE(check.check({7, 20, 20, 0, 0}, kStranger, kRoster).fault);
    EXPECT_EQ(check.check({7, 20, 20, 0, 0}, kStranger, Roster{{7, kRobot}}).fault, BeaconFault::Impersonation)
        << "and holds it to its assignment once that is here";
}

TEST(BeaconCheck, RefusesARobotIdSpokenForByAnotherParticipant) {
    BeaconCheck check = onAHundredCellMap();
    EXPECT_EQ(check.check({3, 21, 20, 0, 0}, kStranger, kRoster).fault, BeaconFault::Impersonation);
    EXPECT_FALSE(check.check({3, 21, 20, 0, 0}, kStranger, Roster{{3, kStranger}}).fault)
        << "a restarted robot is a new participant, and the world's new assignment says so";
}

TEST(BeaconCheck, ReportsTheFirstRefusalOfEachSenderAndFaultOnly) {
    BeaconCheck check = onAHundredCellMap();
    EXPECT_TRUE(check.check({3, 1e9, 0, 0, 0}, kStranger, kRoster).firstOfItsKind);
    EXPECT_FALSE(check.check({3, 1e9, 0, 0, 0}, kStranger, kRoster).firstOfItsKind);
    EXPECT_TRUE(check.check({3, std::numeric_limits<double>::quiet_NaN(), 0, 0, 0}, kStranger, kRoster).firstOfItsKind);
    EXPECT_TRUE(check.check({3, 1e9, 0, 0, 0}, kRobot, kRoster).firstOfItsKind);
    EXPECT_EQ(check.rejectedTotal(), 4u);
}

TEST(BeaconCheck, NamesEachFaultAsSummaryJsonDoes) {
    EXPECT_STREQ(faultName(BeaconFault::NotFinite), "not_finite");
    EXPECT_STREQ(faultName(BeaconFault::OffMap), "off_map");
    EXPECT_STREQ(faultName(BeaconFault::ImplausibleMove), "implausible_move");
    EXPECT_STREQ(faultName(BeaconFault::UnknownId), "unknown_id");
    EXPECT_STREQ(faultName(BeaconFault::Impersonation), "impersonation");
}

}  // namespace
}  // namespace swarm::dds
