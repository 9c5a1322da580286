// The checks that agents and the monitor apply to every sample they take (docs/dds.md).
#include "swarm/dds/sample_check.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <set>

namespace swarm::dds {
namespace {

const SenderKey kRobot{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
const SenderKey kStranger{9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9};
/// Robots 3 and 4 assigned to one participant (it may have joined twice, as two robots).
Roster twoRobots() {
    return Roster{{3, kRobot}, {4, kRobot}};
}

BeaconCheck onAHundredCellMap() {
    return BeaconCheck(100, 100, 0.4, 10);
}  // a run of robots 0..9

TEST(BeaconCheck, BelievesABeaconOnTheMapWithAShortMoveFromItsRobotsParticipant) {
    Roster roster = twoRobots();
    const BeaconCheck check = onAHundredCellMap();
    EXPECT_FALSE(check.check({3, 50.0, 20.5, 0.2, 0.0}, kRobot, roster, 0));
}

TEST(BeaconCheck, RefusesNumbersThatAreNotFinite) {
    Roster roster = twoRobots();
    const BeaconCheck check = onAHundredCellMap();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_EQ(check.check({3, nan, 20, 0, 0}, kRobot, roster, 0), SampleFault::NotFinite);
    EXPECT_EQ(check.check({3, 20, inf, 0, 0}, kRobot, roster, 0), SampleFault::NotFinite);
    EXPECT_EQ(check.check({3, 20, 20, nan, 0}, kRobot, roster, 0), SampleFault::NotFinite);
}

TEST(BeaconCheck, RefusesPositionsMoreThanACellOffTheMap) {
    Roster roster = twoRobots();
    const BeaconCheck check = onAHundredCellMap();
    EXPECT_FALSE(check.check({3, 100.5, -0.5, 0, 0}, kRobot, roster, 0));
    EXPECT_EQ(check.check({3, 1e9, 20, 0, 0}, kRobot, roster, 0), SampleFault::OffMap);
    EXPECT_EQ(check.check({3, 20, -1.5, 0, 0}, kRobot, roster, 0), SampleFault::OffMap);
}

TEST(BeaconCheck, RefusesAMoveLongerThanTheRobotsCanMake) {
    Roster roster = twoRobots();
    const BeaconCheck check = onAHundredCellMap();
    EXPECT_EQ(check.check({3, 20, 20, 30.0, 40.0}, kRobot, roster, 0), SampleFault::ImplausibleMove);
}

TEST(BeaconCheck, RefusesABeaconFromMoreThanATickAhead) {
    Roster roster = twoRobots();
    const BeaconCheck check = onAHundredCellMap();
    EXPECT_FALSE(check.check({3, 20, 20, 0, 0, 41}, kRobot, roster, 40));  // its clock a tick ahead of ours
    EXPECT_FALSE(check.check({3, 20, 20, 0, 0, 2}, kRobot, roster, 40));   // old: the perception's to judge
    EXPECT_EQ(check.check({3, 20, 20, 0, 0, 42}, kRobot, roster, 40), SampleFault::BadTick);
    EXPECT_EQ(check.check({3, 20, 20, 0, 0, 4'000'000'000LL}, kRobot, roster, 40), SampleFault::BadTick);
}

TEST(BeaconCheck, RefusesARobotIdNeitherAssignedNorOfTheRun) {
    Roster roster = twoRobots();
    const BeaconCheck check = onAHundredCellMap();
    EXPECT_EQ(check.check({503, 20, 20, 0, 0}, kRobot, roster, 0), SampleFault::UnknownId);
    EXPECT_EQ(check.check({10, 20, 20, 0, 0}, kRobot, roster, 0), SampleFault::UnknownId);
    Roster lateJoiner{{12, kRobot}};
    EXPECT_EQ(check.check({12, 20, 20, 0, 0}, kRobot, lateJoiner, 0), std::nullopt)
        << "a late joiner beyond the run's count, once assigned, is believed";
}

TEST(BeaconCheck, BelievesTheFirstSpeakerForARobotOfTheRunWhoseAssignmentHasNotArrivedYet) {
    Roster roster = twoRobots();
    const BeaconCheck check = onAHundredCellMap();
    EXPECT_FALSE(check.check({7, 20, 20, 0, 0}, kStranger, roster, 0));
    EXPECT_FALSE(check.check({7, 20, 20.2, 0, 0}, kStranger, roster, 0));
    EXPECT_EQ(check.check({7, 20, 20, 0, 0}, kRobot, roster, 0), SampleFault::Impersonation)
        << "a second participant for the same unassigned id";
    roster.assign(7, kRobot);
    EXPECT_FALSE(check.check({7, 20, 20, 0, 0}, kRobot, roster, 0))
        << "the world's word replaces the first speaker";
    EXPECT_EQ(check.check({7, 20, 20, 0, 0}, kStranger, roster, 0), SampleFault::Impersonation);
}

TEST(BeaconCheck, RefusesARobotIdSpokenForByAnotherParticipant) {
    Roster roster = twoRobots();
    const BeaconCheck check = onAHundredCellMap();
    EXPECT_EQ(check.check({3, 21, 20, 0, 0}, kStranger, roster, 0), SampleFault::Impersonation);
    roster.assign(3, kStranger);
    EXPECT_FALSE(check.check({3, 21, 20, 0, 0}, kStranger, roster, 0))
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

TEST(Roster, AdmitsTelemetryAsItAdmitsBeacons) {
    Roster roster = twoRobots();
    EXPECT_FALSE(roster.admit(3, kRobot, 10));
    EXPECT_EQ(roster.admit(3, kStranger, 10), SampleFault::Impersonation);
    EXPECT_FALSE(roster.admit(7, kStranger, 10)) << "of the run, not assigned yet";
    EXPECT_EQ(roster.admit(10, kStranger, 10), SampleFault::UnknownId);
}

TEST(Roster, CountsTheParticipantsThatSpeakForRobotsOnceEachHoweverManyRobotsTheyHold) {
    Roster roster;
    roster.assign(1, kRobot);
    roster.assign(2, kRobot);  // two robots of one process
    EXPECT_EQ(roster.speakers(), 1u);
    EXPECT_FALSE(roster.admit(5, kStranger, 10));
    EXPECT_EQ(roster.speakers(), 2u);
    roster.assign(5, kRobot);
    EXPECT_EQ(roster.speakers(), 1u) << "the world gave robot 5 to the first process";
}

TEST(Roster, SaysWhichParticipantTheWorldLastGaveARobotTo) {
    Roster roster;
    EXPECT_EQ(roster.holderOf(1), std::nullopt);
    EXPECT_FALSE(roster.admit(1, kRobot, 10));
    EXPECT_EQ(roster.holderOf(1), std::nullopt) << "a first speaker is not the world's word";
    roster.assign(1, kRobot);
    EXPECT_EQ(roster.holderOf(1), kRobot);
    roster.assign(1, kStranger);  // the robot's process moved to a new participant
    EXPECT_EQ(roster.holderOf(1), kStranger);
}

TEST(WorldSource, TheFirstSenderOfStateIsTheWorldAndNoOtherIsBelieved) {
    WorldSource world;
    const Presence none;
    EXPECT_TRUE(world.believe(kRobot, none));
    EXPECT_FALSE(world.believe(kStranger, none));
    EXPECT_TRUE(world.believe(kRobot, none));
    EXPECT_EQ(world.successions(), 0);
}

TEST(WorldSource, OnceTheWorldHasLeftTheDomainTheNextToSpeakIsTheWorld) {
    WorldSource world;
    Presence presence;
    presence.arrived(kRobot);
    EXPECT_TRUE(world.believe(kRobot, presence));
    presence.left(kRobot);
    EXPECT_TRUE(world.believe(kStranger, presence)) << "the restarted world";
    EXPECT_EQ(world.successions(), 1);
    EXPECT_FALSE(world.believe(kRobot, presence)) << "the world that left does not come back";
    SenderKey third = kStranger;
    third[0] ^= 0xFF;
    EXPECT_FALSE(world.believe(third, presence)) << "while the new world is there";
}

TEST(WorldSource, TheWorldIsGoneFromItsLeavingUntilAnotherWorldSpeaks) {
    WorldSource world("run-d7-1");
    Presence presence;
    EXPECT_FALSE(world.gone(presence)) << "no world yet is not a world gone";
    presence.arrived(worldPrefix("run-d7-1", 0));
    EXPECT_TRUE(world.believe(worldPrefix("run-d7-1", 0), presence));
    EXPECT_FALSE(world.gone(presence));
    presence.left(worldPrefix("run-d7-1", 0));
    EXPECT_TRUE(world.gone(presence));
    presence.arrived(worldPrefix("run-d7-1", 1));
    EXPECT_TRUE(world.gone(presence)) << "discovered, but it has not spoken as the world yet";
    EXPECT_TRUE(world.believe(worldPrefix("run-d7-1", 1), presence));
    EXPECT_FALSE(world.gone(presence));
}

TEST(WorldSource, ToldTheRunOnlyItsWorldsParticipantsAreBelievedFromTheFirstSampleOn) {
    WorldSource world("run-d7-1");
    const Presence none;
    EXPECT_FALSE(world.believe(kStranger, none)) << "speaking first makes no world";
    EXPECT_TRUE(world.believe(worldPrefix("run-d7-1", 0), none));
    EXPECT_FALSE(world.believe(worldPrefix("run-d7-2", 0), none)) << "another run's world on the domain";
    EXPECT_TRUE(world.believe(worldPrefix("run-d7-1", 1), none)) << "its restart: no lease to wait out";
    EXPECT_EQ(world.successions(), 1);
    EXPECT_FALSE(world.believe(worldPrefix("run-d7-1", kWorldIncarnations), none));
}

TEST(WorldSource, EachIncarnationOfARunsWorldHasAPrefixOfItsOwnThatFastDdsTakesForAProcessOfItsOwn) {
    std::set<std::array<std::uint8_t, 8>> processes;
    for (const char* run : {"run-d7-1", "run-d7-2", "a"}) {
        for (int k = 0; k < kWorldIncarnations; ++k) {
            const SenderKey prefix = worldPrefix(run, k);
            EXPECT_EQ(prefix[0], 0x01);
            EXPECT_EQ(prefix[1], 0x0f) << "eProsima's vendor id";
            EXPECT_EQ(prefix, worldPrefix(run, k)) << "the same in every process";
            std::array<std::uint8_t, 8> process{};
            std::copy(prefix.begin(), prefix.begin() + 8, process.begin());
            processes.insert(process);
        }
    }
    EXPECT_EQ(processes.size(), 3u * kWorldIncarnations)
        << "Fast DDS delivers in-process between prefixes whose first 8 bytes match (Guid.h)";
}

TEST(SenderKey, ReadsBackTheHexItIsWrittenAsAndNothingElse) {
    EXPECT_EQ(senderKeyFromHex(hexOf(kStranger)), kStranger);
    EXPECT_FALSE(senderKeyFromHex(""));
    EXPECT_FALSE(senderKeyFromHex(hexOf(kStranger) + "0"));
    EXPECT_FALSE(senderKeyFromHex("zz" + hexOf(kStranger).substr(2)));
    EXPECT_FALSE(senderKeyFromHex("AB" + hexOf(kStranger).substr(2))) << "hexOf writes lower case";
}

TEST(Presence, AParticipantIsHereFromItsDiscoveryUntilItLeavesAndHasLeftUntilItIsFoundAgain) {
    Presence presence;
    EXPECT_FALSE(presence.isHere(kRobot));
    EXPECT_FALSE(presence.hasLeft(kRobot)) << "never seen is not gone";
    presence.arrived(kRobot);
    EXPECT_TRUE(presence.isHere(kRobot));
    presence.left(kRobot);
    EXPECT_FALSE(presence.isHere(kRobot));
    EXPECT_TRUE(presence.hasLeft(kRobot));
    presence.arrived(kRobot);  // a partition that healed
    EXPECT_TRUE(presence.isHere(kRobot));
    EXPECT_FALSE(presence.hasLeft(kRobot));
    EXPECT_FALSE(presence.isHere(kStranger));
}

TEST(BeaconCheck, NamesEachFaultAsSummaryJsonDoes) {
    EXPECT_STREQ(faultName(SampleFault::NotFinite), "not_finite");
    EXPECT_STREQ(faultName(SampleFault::OffMap), "off_map");
    EXPECT_STREQ(faultName(SampleFault::ImplausibleMove), "implausible_move");
    EXPECT_STREQ(faultName(SampleFault::UnknownId), "unknown_id");
    EXPECT_STREQ(faultName(SampleFault::Impersonation), "impersonation");
    EXPECT_STREQ(faultName(SampleFault::ForeignState), "foreign_state");
    EXPECT_STREQ(faultName(SampleFault::BadTile), "bad_tile");
    EXPECT_STREQ(faultName(SampleFault::BadTick), "bad_tick");
}

}  // namespace
}  // namespace swarm::dds
