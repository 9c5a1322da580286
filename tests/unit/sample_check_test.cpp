// The checks that agents and the monitor apply to every sample they take (docs/dds.md).
#include "swarm/dds/sample_check.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace swarm::dds {
namespace {

const SenderKey kRobot{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
const SenderKey kStranger{9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9};
const Roster kRoster{{3, kRobot}, {4, kRobot}};  // one participant may have joined twice, as two robots

BeaconCheck onAHundredCellMap() {
    return BeaconCheck(100, 100, 0.4, 10);
}  // a run of robots 0..9

TEST(BeaconCheck, BelievesABeaconOnTheMapWithAShortMoveFromItsRobotsParticipant) {
    const BeaconCheck check = onAHundredCellMap();
    EXPECT_FALSE(check.check({3, 50.0, 20.5, 0.2, 0.0}, kRobot, kRoster));
}

TEST(BeaconCheck, RefusesNumbersThatAreNotFinite) {
    const BeaconCheck check = onAHundredCellMap();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_EQ(check.check({3, nan, 20, 0, 0}, kRobot, kRoster), SampleFault::NotFinite);
    EXPECT_EQ(check.check({3, 20, inf, 0, 0}, kRobot, kRoster), SampleFault::NotFinite);
    EXPECT_EQ(check.check({3, 20, 20, nan, 0}, kRobot, kRoster), SampleFault::NotFinite);
}

TEST(BeaconCheck, RefusesPositionsMoreThanACellOffTheMap) {
    const BeaconCheck check = onAHundredCellMap();
    EXPECT_FALSE(check.check({3, 100.5, -0.5, 0, 0}, kRobot, kRoster));
    EXPECT_EQ(check.check({3, 1e9, 20, 0, 0}, kRobot, kRoster), SampleFault::OffMap);
    EXPECT_EQ(check.check({3, 20, -1.5, 0, 0}, kRobot, kRoster), SampleFault::OffMap);
}

TEST(BeaconCheck, RefusesAMoveLongerThanTheRobotsCanMake) {
    const BeaconCheck check = onAHundredCellMap();
    EXPECT_EQ(check.check({3, 20, 20, 30.0, 40.0}, kRobot, kRoster), SampleFault::ImplausibleMove);
}

TEST(BeaconCheck, RefusesARobotIdNeitherAssignedNorOfTheRun) {
    const BeaconCheck check = onAHundredCellMap();
    EXPECT_EQ(check.check({503, 20, 20, 0, 0}, kRobot, kRoster), SampleFault::UnknownId);
    EXPECT_EQ(check.check({10, 20, 20, 0, 0}, kRobot, kRoster), SampleFault::UnknownId);
    EXPECT_EQ(check.check({12, 20, 20, 0, 0}, kRobot, Roster{{12, kRobot}}), std::nullopt)
        << "a late joiner beyond the run's count, once assigned, is believed";
}

TEST(BeaconCheck, BelievesARobotOfTheRunWhoseAssignmentHasNotArrivedYet) {
    const BeaconCheck check = onAHundredCellMap();
    EXPECT_FALSE(check.check({7, 20, 20, 0, 0}, kStranger, kRoster));
    EXPECT_EQ(check.check({7, 20, 20, 0, 0}, kStranger, Roster{{7, kRobot}}), SampleFault::Impersonation)
        << "and holds it to its assignment once that is here";
}

TEST(BeaconCheck, RefusesARobotIdSpokenForByAnotherParticipant) {
    const BeaconCheck check = onAHundredCellMap();
    EXPECT_EQ(check.check({3, 21, 20, 0, 0}, kStranger, kRoster), SampleFault::Impersonation);
    EXPECT_FALSE(check.check({3, 21, 20, 0, 0}, kStranger, Roster{{3, kStranger}}))
        << "a restarted robot is a new participant, and the world's new assignment says so";
}

TEST(Refusals, CountEveryRefusalAndReportTheFirstOfEachSenderAndFaultOnly) {
    Refusals refusals;
    EXPECT_TRUE(refusals.count(SampleFault::OffMap, kStranger));
    EXPECT_FALSE(refusals.count(SampleFault::OffMap, kStranger));
    EXPECT_TRUE(refusals.count(SampleFault::NotFinite, kStranger));
    EXPECT_TRUE(refusals.count(SampleFault::OffMap, kRobot));
    EXPECT_EQ(refusals.of(SampleFault::OffMap), 3u);
    EXPECT_EQ(refusals.of(SampleFault::OffMap) + refusals.of(SampleFault::NotFinite), 4u);
}

TEST(SpeakerFault, TelemetryIsHeldToTheRosterAsBeaconsAre) {
    EXPECT_FALSE(speakerFault(3, kRobot, kRoster, 10));
    EXPECT_EQ(speakerFault(3, kStranger, kRoster, 10), SampleFault::Impersonation);
    EXPECT_FALSE(speakerFault(7, kStranger, kRoster, 10)) << "of the run, not assigned yet";
    EXPECT_EQ(speakerFault(10, kStranger, kRoster, 10), SampleFault::UnknownId);
}

TEST(WorldSource, TheFirstSenderOfStateIsTheWorldAndNoOtherIsBelieved) {
    WorldSource world;
    const Departures none;
    EXPECT_TRUE(world.believe(kRobot, none));
    EXPECT_FALSE(world.believe(kStranger, none));
    EXPECT_TRUE(world.believe(kRobot, none));
    EXPECT_EQ(world.successions(), 0);
}

TEST(WorldSource, OnceTheWorldHasLeftTheDomainTheNextToSpeakIsTheWorld) {
    WorldSource world;
    Departures departed;
    EXPECT_TRUE(world.believe(kRobot, departed));
    departed.add(kRobot);
    EXPECT_TRUE(world.believe(kStranger, departed)) << "the restarted world";
    EXPECT_EQ(world.successions(), 1);
    EXPECT_FALSE(world.believe(kRobot, departed)) << "the world that left does not come back";
    SenderKey third = kStranger;
    third[0] ^= 0xFF;
    EXPECT_FALSE(world.believe(third, departed)) << "while the new world is there";
}

TEST(BeaconCheck, NamesEachFaultAsSummaryJsonDoes) {
    EXPECT_STREQ(faultName(SampleFault::NotFinite), "not_finite");
    EXPECT_STREQ(faultName(SampleFault::OffMap), "off_map");
    EXPECT_STREQ(faultName(SampleFault::ImplausibleMove), "implausible_move");
    EXPECT_STREQ(faultName(SampleFault::UnknownId), "unknown_id");
    EXPECT_STREQ(faultName(SampleFault::Impersonation), "impersonation");
    EXPECT_STREQ(faultName(SampleFault::ForeignState), "foreign_state");
    EXPECT_STREQ(faultName(SampleFault::BadTile), "bad_tile");
}

}  // namespace
}  // namespace swarm::dds
