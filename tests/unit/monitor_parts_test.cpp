// The monitor's parts without DDS: the robots it tracks from beacons, when the swarm has converged, and
// the summary it writes.
#include <gtest/gtest.h>

#include "swarm/dds/node_key.hpp"
#include "swarm/monitor/node_links.hpp"
#include "swarm/monitor/robot_tracks.hpp"
#include "swarm/monitor/run_summary.hpp"

namespace swarm::monitor {
namespace {

using core::Vec2;
constexpr long long kSecond = 1'000'000'000;

HeardBeacon beacon(std::uint32_t id, Vec2 pos, std::uint64_t seq, long long stampNs,
                   Vec2 move = Vec2::Zero()) {
    HeardBeacon b;
    b.id = id;
    b.pos = pos;
    b.lastMove = move;
    b.seq = seq;
    b.stampNs = stampNs;
    return b;
}

/// The ids of the robots silent() gave up.
std::vector<std::uint32_t> ids(const std::vector<Silenced>& lost) {
    std::vector<std::uint32_t> out;
    for (const Silenced& s : lost) {
        out.push_back(s.id);
    }
    return out;
}

msg::NodeDelivery heardOn(const std::string& node, std::uint32_t fresh) {
    msg::NodeDelivery d;
    d.node(dds::nodeKey(node));
    d.in_range_fresh(fresh);
    return d;
}

TEST(NodeLinks, CountsWhomEachRobotShouldHearAgainstWhomItHeldFreshByThePairOfNodes) {
    NodeLinks links;
    links.place(1, "node-a");
    links.place(2, "node-a");
    links.place(3, "node-b");
    // Robot 1 should hear 2 (node-a), 3 (node-b) and 4 (no telemetry yet: left out); it held one on each
    // node, and says it held 3 on node-b, more than it should: counted as the one it should.
    links.count(1, {2, 3, 4}, {heardOn("node-a", 1), heardOn("node-b", 3)});
    links.count(3, {1, 2}, {heardOn("node-a", 1)});
    using Pair = NodeLinks::Pair;
    EXPECT_EQ(links.total().at(Pair("node-a", "node-a")).expected, 1u);
    EXPECT_EQ(links.total().at(Pair("node-a", "node-a")).heard, 1u);
    EXPECT_EQ(links.total().at(Pair("node-b", "node-a")).heard, 1u);
    EXPECT_EQ(links.total().at(Pair("node-a", "node-b")).expected, 2u);
    EXPECT_EQ(links.total().at(Pair("node-a", "node-b")).heard, 1u);
    EXPECT_EQ(links.total().size(), 3u);
    EXPECT_EQ(links.robotsByNode().at("node-a"), (std::vector<std::uint32_t>{1, 2}));
    EXPECT_EQ(*links.nameOf(dds::nodeKey("node-b")), "node-b");
    EXPECT_EQ(links.nameOf(dds::nodeKey("node-c")), nullptr);
}

TEST(NodeLinks, APairBelowHalfItsDeliveryInAWindowIsCutAndHeardAgainFromNinetyPercent) {
    NodeLinks links;
    links.place(1, "node-a");
    links.place(2, "node-b");
    links.count(1, {2}, {});  // one expected, none heard: too few to judge
    EXPECT_TRUE(links.judge().empty());
    for (int k = 0; k < 6; ++k) {
        links.count(1, {2}, {heardOn("node-b", k < 2 ? 1 : 0)});  // 2 of 6
    }
    const auto cut = links.judge();
    ASSERT_EQ(cut.size(), 1u);
    EXPECT_TRUE(cut[0].cut);
    EXPECT_EQ(cut[0].pair, NodeLinks::Pair("node-b", "node-a"));
    EXPECT_NEAR(cut[0].delivery, 2.0 / 6.0, 1e-12);
    for (int k = 0; k < 10; ++k) {
        links.count(1, {2}, {heardOn("node-b", k < 8 ? 1 : 0)});  // 8 of 10: better, not yet heard again
    }
    EXPECT_TRUE(links.judge().empty());
    EXPECT_TRUE(links.judge().empty()) << "an empty window changes nothing";
    for (int k = 0; k < 10; ++k) {
        links.count(1, {2}, {heardOn("node-b", k < 9 ? 1 : 0)});
    }
    const auto heard = links.judge();
    ASSERT_EQ(heard.size(), 1u);
    EXPECT_FALSE(heard[0].cut);
    EXPECT_EQ(links.total().at(NodeLinks::Pair("node-b", "node-a")).expected, 27u);
}

TEST(NodeLinks, ANameThatIsNotANodeNameIsUnnamed) {
    NodeLinks links;
    links.place(1, "two words");
    links.place(2, "");
    EXPECT_EQ(*links.nodeOf(1), NodeLinks::kUnnamed);
    EXPECT_EQ(links.robotsByNode().at(NodeLinks::kUnnamed).size(), 2u);
    EXPECT_EQ(links.nodeOf(3), nullptr);
}

TEST(NodeKey, NamesAreOneWordOfAtMostSixtyFourCharactersAndTheirKeysDiffer) {
    EXPECT_TRUE(dds::isNodeName("node-1"));
    EXPECT_TRUE(dds::isNodeName("ip-10-0-0-7.eu-west-1.compute.internal"));
    EXPECT_FALSE(dds::isNodeName(""));
    EXPECT_FALSE(dds::isNodeName("node 1"));
    EXPECT_FALSE(dds::isNodeName(std::string(65, 'a')));
    EXPECT_NE(dds::nodeKey("node-1"), dds::nodeKey("node-2"));
    EXPECT_EQ(dds::nodeKey("node-1"), dds::nodeKey(std::string("node-1")));
}

TEST(RobotTracks, ARobotJoinsMovesAndItsDistanceIsItsMovesOrTheChordOverAGap) {
    RobotTracks tracks;
    EXPECT_EQ(tracks.hear(beacon(4, {10, 10}, 1, 100), 0), RobotTracks::News::Joined);
    EXPECT_EQ(tracks.hear(beacon(4, {10.5, 10}, 2, 200, {0.5, 0}), 0), RobotTracks::News::Moved);
    // seq 3 was lost: the chord from (10.5, 10) to (10.5, 13), not the beacon's own last move.
    EXPECT_EQ(tracks.hear(beacon(4, {10.5, 13}, 4, 400, {0, 0.5}), 0), RobotTracks::News::Moved);
    EXPECT_EQ(tracks.hear(beacon(4, {10.5, 13}, 4, 400), 0), RobotTracks::News::Duplicate)
        << "the same beacon from the robot's other cell during a handover";
    const SwarmSnapshot s = tracks.snapshot(7, 1.0);
    EXPECT_DOUBLE_EQ(s.totalDistance, 1.0 + 0.5 + 3.0);
    ASSERT_EQ(s.frame.robots.size(), 1u);
    EXPECT_EQ(s.frame.tick, 7);
    EXPECT_EQ(s.frame.robots[0].pos, Vec2(10.5, 13));
}

TEST(RobotTracks, SilentRobotsAreLostOnceAndComeBackAsRejoined) {
    RobotTracks tracks;
    tracks.hear(beacon(1, {1, 1}, 1, 10), 0);
    tracks.hear(beacon(2, {2, 2}, 1, 10), kSecond);
    EXPECT_EQ(ids(tracks.silent(kSecond + kSecond / 2, kSecond, 10 * kSecond)),
              std::vector<std::uint32_t>{1});
    EXPECT_TRUE(tracks.silent(kSecond + kSecond / 2, kSecond, 10 * kSecond).empty()) << "reported once";
    EXPECT_EQ(tracks.snapshot(0, 0).positions.size(), 1u) << "a lost robot is not placed";
    EXPECT_EQ(tracks.hear(beacon(1, {1, 1}, 2, 20), 2 * kSecond), RobotTracks::News::Rejoined);
    EXPECT_EQ(tracks.alivePositions().size(), 2u);
}

TEST(RobotTracks, TheLongestSilenceIsOfARobotNotLostAndNotAcrossItsLossOrARestart) {
    RobotTracks tracks;
    EXPECT_FALSE(tracks.longestSilence());
    tracks.hear(beacon(1, {1, 1}, 1, 10), 0);
    tracks.hear(beacon(2, {2, 2}, 1, 10), 0);
    EXPECT_FALSE(tracks.longestSilence()) << "one beacon each: no gap yet";
    tracks.hear(beacon(1, {1, 1}, 2, 20), 300);
    tracks.hear(beacon(2, {2, 2}, 2, 20), 800);
    tracks.hear(beacon(1, {1, 1}, 3, 30), 900);
    ASSERT_TRUE(tracks.longestSilence());
    EXPECT_EQ(tracks.longestSilence()->id, 2u);
    EXPECT_EQ(tracks.longestSilence()->ns, 800);
    EXPECT_EQ(tracks.longestSilence()->endedAtNs, 800);
    // Robot 1 lost, then heard again: the gap it was lost for is not a live robot's silence.
    tracks.silent(900 + kSecond + 1, kSecond, 10 * kSecond);
    tracks.hear(beacon(1, {1, 1}, 4, 40), 5 * kSecond);
    EXPECT_EQ(tracks.longestSilence()->ns, 800);
    tracks.listenAgain(6 * kSecond);
    tracks.hear(beacon(2, {2, 2}, 3, 30), 8 * kSecond);
    EXPECT_EQ(tracks.longestSilence()->ns, 800) << "a gap across the monitor's own new participant";
}

TEST(RobotTracks, AfterANewParticipantTheAliveRobotsAreWaitedForAgainAndTheLostStayLost) {
    RobotTracks tracks;
    tracks.hear(beacon(1, {1, 1}, 1, 10), 0);
    tracks.hear(beacon(2, {2, 2}, 1, 10), 0);
    tracks.silent(2 * kSecond, kSecond, 10 * kSecond);   // both lost
    tracks.hear(beacon(1, {1, 1}, 2, 20), 3 * kSecond);  // 1 is back
    tracks.listenAgain(4 * kSecond);
    EXPECT_TRUE(tracks.rehearing()) << "no verdict until the new participant hears robot 1";
    EXPECT_EQ(tracks.unheardSinceResume(), std::vector<std::uint32_t>{1});
    EXPECT_EQ(tracks.accountedFor(), 1u) << "robot 2, lost, is accounted for";
    EXPECT_TRUE(tracks.silent(6 * kSecond, kSecond, 10 * kSecond).empty()) << "the rediscovery allowance";
    EXPECT_EQ(tracks.hear(beacon(2, {2, 2}, 2, 30), 7 * kSecond), RobotTracks::News::Rejoined);
    EXPECT_EQ(tracks.hear(beacon(1, {1, 1}, 3, 30), 7 * kSecond), RobotTracks::News::Moved);
    EXPECT_FALSE(tracks.rehearing());
}

TEST(RobotTracks, TheScenariosFailuresGoAtOnceAndTheNeighboursInRangeAreTheAliveOthers) {
    RobotTracks tracks;
    tracks.hear(beacon(0, {0, 0}, 1, 1), 0);
    tracks.hear(beacon(1, {3, 4}, 1, 1), 0);   // 5 cells away
    tracks.hear(beacon(2, {0, 9}, 1, 1), 0);   // 9
    tracks.hear(beacon(3, {0, 20}, 1, 1), 0);  // 20
    EXPECT_EQ(tracks.inRangeOf(0, 10, {}, 0, 0).size(), 2u);
    EXPECT_EQ(tracks.fail({2}), std::vector<std::uint32_t>{2});
    EXPECT_EQ(tracks.inRangeOf(0, 10, {}, 0, 0).size(), 1u) << "a lost robot is not expected to be heard";
    EXPECT_TRUE(tracks.inRangeOf(42, 10, {}, 0, 0).empty());
}

TEST(RobotTracks, ANeighbourTheScenariosPartitionCutsOffIsNotExpectedToBeHeardWhileItLasts) {
    RobotTracks tracks;
    tracks.hear(beacon(0, {0, 0}, 1, 1), 0);
    tracks.hear(beacon(1, {3, 4}, 1, 1), 0);
    tracks.hear(beacon(2, {0, 9}, 1, 1), 0);
    const std::vector<core::Partition> partitions = {{10, 20, {1}}};  // robot 1 apart from ticks 10 to 19
    EXPECT_EQ(tracks.inRangeOf(0, 10, partitions, 9, 0), (std::vector<std::uint32_t>{1, 2}));
    EXPECT_EQ(tracks.inRangeOf(0, 10, partitions, 10, 0), (std::vector<std::uint32_t>{2}));
    EXPECT_TRUE(tracks.inRangeOf(1, 10, partitions, 19, 0).empty());
    EXPECT_EQ(tracks.inRangeOf(0, 10, partitions, 20, 0), (std::vector<std::uint32_t>{1, 2}));
}

TEST(RobotTracks, ANeighbourTheMonitorHasNotHeardLatelyIsNotExpectedToBeHeard) {
    RobotTracks tracks;
    tracks.hear(beacon(0, {0, 0}, 1, 1), 3 * kSecond);
    tracks.hear(beacon(1, {3, 4}, 1, 1), 1 * kSecond);  // killed, not lost yet
    tracks.hear(beacon(2, {0, 9}, 1, 1), 3 * kSecond);
    EXPECT_EQ(tracks.inRangeOf(0, 10, {}, 30, 2 * kSecond), std::vector<std::uint32_t>{2});
    EXPECT_EQ(tracks.inRangeOf(0, 10, {}, 30, kSecond), (std::vector<std::uint32_t>{1, 2}));
}

TEST(RobotTracks, ARobotTheScenarioFailedStaysLostThoughABeaconItSentBeforeComesAfter) {
    RobotTracks tracks;
    tracks.hear(beacon(4, {2, 2}, 1, 10), 0);
    tracks.hear(beacon(5, {3, 3}, 1, 10), 0);
    EXPECT_EQ(ids(tracks.silent(2 * kSecond, kSecond, 10 * kSecond)), (std::vector<std::uint32_t>{4, 5}));
    tracks.hear(beacon(4, {2, 2}, 2, 20), 2 * kSecond);
    EXPECT_EQ(tracks.fail({4, 5}), std::vector<std::uint32_t>{4}) << "5 was already lost to silence";
    EXPECT_EQ(tracks.hear(beacon(4, {2.5, 2}, 3, 30), 2 * kSecond), RobotTracks::News::FromFailed)
        << "the beacon of the failing tick, still in flight, is no rejoin";
    EXPECT_EQ(tracks.hear(beacon(5, {3, 3}, 2, 30), 2 * kSecond), RobotTracks::News::FromFailed);
    EXPECT_TRUE(tracks.fail({4, 5}).empty()) << "so the scenario's failure is not reported again";
    const SwarmSnapshot s = tracks.snapshot(3, 0);
    EXPECT_TRUE(s.positions.empty());
    ASSERT_EQ(s.frame.robots.size(), 2u);
    EXPECT_EQ(s.frame.robots[0].pos, Vec2(2, 2)) << "where it was when it failed";
}

TEST(RobotTracks, ARobotFailedBeforeTheMonitorHeardItIsLostAtOnceAndNotWaitedFor) {
    RobotTracks tracks;
    tracks.hear(beacon(1, {1, 1}, 1, 10), 0);
    EXPECT_EQ(tracks.accountedFor(), 1u);
    EXPECT_EQ(tracks.fail({7}), std::vector<std::uint32_t>{7});
    EXPECT_EQ(tracks.accountedFor(), 2u) << "so the monitor does not wait to hear it before it judges";
    EXPECT_EQ(tracks.hear(beacon(7, {1, 1}, 1, 10), 0), RobotTracks::News::FromFailed);
    EXPECT_EQ(tracks.accountedFor(), 2u);
    EXPECT_TRUE(tracks.fail({7}).empty());
    EXPECT_EQ(tracks.snapshot(0, 0).frame.robots.size(), 1u) << "nowhere to place it";
}

TEST(RobotTracks, ARestartedMonitorStartsFromTheRecordsLastFrame) {
    RobotTracks tracks;
    tracks.resumeFrom({50, {{0, {1, 1}, true, true}, {1, {2, 2}, false, false}}}, 5 * kSecond);
    EXPECT_EQ(tracks.accountedFor(), 1u) << "robot 1 was lost before; robot 0 is to be heard again";
    const SwarmSnapshot s = tracks.snapshot(50, 12.0);
    EXPECT_EQ(s.positions.size(), 1u);
    EXPECT_EQ(s.converged, 1);
    EXPECT_DOUBLE_EQ(s.totalDistance, 12.0);
    // Its first beacon after the gap adds the chord from the frame's position.
    EXPECT_EQ(tracks.hear(beacon(0, {1, 4}, 9, 1), 5 * kSecond), RobotTracks::News::Moved);
    EXPECT_DOUBLE_EQ(tracks.snapshot(51, 12.0).totalDistance, 15.0);
    EXPECT_EQ(tracks.accountedFor(), 2u);
}

TEST(RobotTracks, ARestartedMonitorWaitsToHearEachRobotAgainBeforeItCountsItAndGivesItUpOnlyLate) {
    // Seen in CI: 1 s after a restart all 12 robots were logged lost, four were heard again, and the run
    // was judged converged with 4 alive (exit 0). A new participant needs seconds to discover a swarm.
    RobotTracks tracks;
    tracks.resumeFrom({50, {{0, {1, 1}, true, true}, {1, {2, 2}, true, true}, {2, {3, 3}, true, true}}},
                      5 * kSecond);
    EXPECT_EQ(tracks.accountedFor(), 0u) << "nobody heard since the restart: judging must wait";
    EXPECT_TRUE(tracks.rehearing());
    EXPECT_TRUE(tracks.silent(7 * kSecond, kSecond, 10 * kSecond).empty()) << "no lost burst after 1 s";
    tracks.hear(beacon(0, {1, 1}, 9, 1), 7 * kSecond);
    tracks.hear(beacon(1, {2, 2}, 9, 1), 8 * kSecond);
    EXPECT_EQ(tracks.accountedFor(), 2u);
    EXPECT_EQ(tracks.unheardSinceResume(), std::vector<std::uint32_t>{2u})
        << "what a summary now would not know";
    const std::vector<Silenced> lost = tracks.silent(9 * kSecond + kSecond / 2, kSecond, 10 * kSecond);
    ASSERT_EQ(lost.size(), 2u);
    EXPECT_EQ(lost[0].id, 0u);
    EXPECT_FALSE(lost[0].sinceRestart) << "heard again, then silent for 1 s: lost as any robot";
    EXPECT_EQ(lost[1].id, 1u);
    EXPECT_TRUE(tracks.silent(15 * kSecond, kSecond, 10 * kSecond).empty());
    const std::vector<Silenced> late = tracks.silent(15 * kSecond + 1, kSecond, 10 * kSecond);
    ASSERT_EQ(late.size(), 1u);
    EXPECT_EQ(late[0].id, 2u);
    EXPECT_TRUE(late[0].sinceRestart) << "never heard in the 10 s since the restart";
    EXPECT_EQ(tracks.accountedFor(), 3u) << "given up: no longer waited for";
    EXPECT_FALSE(tracks.rehearing());
}

TEST(RunSummary, AddsUpTheAgentsTelemetryAndStatesTheRecordsGaps) {
    config::ScenarioSpec spec;
    spec.name = "circle";
    spec.agents = 2;
    spec.seed = 3;
    spec.rCovCells = 8;
    msg::RunControl control;
    control.tick_ns(100'000'000);
    control.rejected_at_world()[1] = 4;
    std::vector<record::TickSample> series(3);
    for (int k = 0; k < 3; ++k) {
        series[static_cast<std::size_t>(k)].tick = k == 2 ? 5 : k;  // ticks 2, 3 and 4 missing
        series[static_cast<std::size_t>(k)].alive = 2;
    }
    series.back().totalDistance = 9.5;
    series.back().placement.coverageRate = 0.42;
    std::map<std::uint32_t, msg::Telemetry> telemetry;
    telemetry[0].beacons_received(90);
    telemetry[0].beacons_lost(10);
    telemetry[0].beacon_ages(2);
    telemetry[0].beacon_age_sum_ms(300);
    telemetry[1].beacons_received(100);
    telemetry[1].samples_rejected()[0] = 7;
    Checkpoint figures;
    figures.restarts = 1;
    figures.beaconsAtMonitor = 55;
    figures.inRangeExpected = 10;
    figures.inRangeHeard = 9;
    figures.refusedAtMonitor[2] = 3;
    MonitorOptions options;
    options.network.transport = dds::Transport::Udp;
    const std::vector<double> ages = {1, 2, 3, 4, 100};
    const std::map<std::uint32_t, msg::Telemetry> noneSettled;

    const record::RunSummary s = summarizeRun(
        {spec, control, series, 4, telemetry, noneSettled, figures, options, ages, /*ticksMissingAtEnd=*/2});
    EXPECT_EQ(s.mode, "distributed");
    EXPECT_EQ(s.ticks, 5);
    EXPECT_EQ(s.convergenceTick, 4);
    EXPECT_DOUBLE_EQ(s.tickMs, 100.0);
    EXPECT_DOUBLE_EQ(s.final.coverageRate, 0.42);
    EXPECT_DOUBLE_EQ(s.totalDistance, 9.5);
    ASSERT_TRUE(s.network);
    const record::NetworkSummary& n = *s.network;
    EXPECT_EQ(n.transport, "udp");
    EXPECT_EQ(n.beaconsReceivedByAgents, 190u);
    EXPECT_EQ(n.beaconsLostByAgents, 10u);
    EXPECT_DOUBLE_EQ(n.agentLossRate, 0.05);
    EXPECT_DOUBLE_EQ(n.agentBeaconAgeMeanMs, 150.0);
    EXPECT_DOUBLE_EQ(n.beaconAgeP50Ms, 3.0);
    EXPECT_DOUBLE_EQ(*n.inRangeDelivery, 0.9);
    EXPECT_FALSE(n.steadyState) << "no telemetry from the steady state on";
    EXPECT_EQ(n.beaconsAtMonitor, 55u);
    EXPECT_EQ(n.rejectedByAgents.at(dds::faultName(static_cast<dds::SampleFault>(0))), 7u);
    EXPECT_EQ(n.rejectedAtMonitor.at(dds::faultName(static_cast<dds::SampleFault>(2))), 3u);
    EXPECT_EQ(n.rejectedAtWorld.at(dds::faultName(static_cast<dds::SampleFault>(1))), 4u);
    EXPECT_EQ(n.rejectedAtMonitor.size(), static_cast<std::size_t>(dds::kSampleFaultKinds))
        << "every fault named";
    ASSERT_TRUE(s.continuity);
    EXPECT_EQ(s.continuity->monitorRestarts, 1);
    EXPECT_EQ(s.continuity->ticksMissing, 3 + 2);
    EXPECT_DOUBLE_EQ(measuredLoss(telemetry), 0.05);
}

TEST(RunSummary, SaysTheRobotsOfEachNodeAndTheDeliveryAndBeaconAgeBetweenEachPairOfNodes) {
    config::ScenarioSpec spec;
    spec.agents = 2;
    msg::RunControl control;
    control.tick_ns(100'000'000);
    std::vector<record::TickSample> series(1);
    NodeLinks links;
    links.place(0, "node-a");
    links.place(1, "node-b");
    for (int k = 0; k < 4; ++k) {
        links.count(0, {1}, {heardOn("node-b", k < 3 ? 1 : 0)});
    }
    std::map<std::uint32_t, msg::Telemetry> telemetry;
    msg::NodeDelivery fromB = heardOn("node-b", 1);
    fromB.beacon_age_sum_ms(30);
    fromB.beacon_ages(10);
    fromB.beacons_lost(10);
    msg::NodeDelivery fromNowhere = heardOn("node-z", 1);  // a key no robot's node has: left out
    fromNowhere.beacon_ages(5);
    telemetry[0].by_node({fromB, fromNowhere});
    const Checkpoint figures;
    const MonitorOptions options;
    const std::vector<double> ages;
    SummaryInputs in{spec, control, series, std::nullopt, telemetry, telemetry, figures, options, ages};
    in.nodeLinks = &links;
    const record::RunSummary s = summarizeRun(in);
    const record::NetworkSummary& n = *s.network;
    EXPECT_EQ(n.robotsByNode.at("node-a"), (std::vector<std::uint32_t>{0}));
    EXPECT_EQ(n.robotsByNode.at("node-b"), (std::vector<std::uint32_t>{1}));
    ASSERT_EQ(n.betweenNodes.size(), 1u);
    EXPECT_EQ(n.betweenNodes[0].from, "node-b");
    EXPECT_EQ(n.betweenNodes[0].to, "node-a");
    EXPECT_EQ(n.betweenNodes[0].expected, 4u);
    EXPECT_EQ(n.betweenNodes[0].heard, 3u);
    EXPECT_DOUBLE_EQ(n.betweenNodes[0].beaconAgeMeanMs, 3.0);
    EXPECT_DOUBLE_EQ(n.betweenNodes[0].lossRate, 0.5);
    const std::string json = record::summaryJson(s);
    EXPECT_NE(json.find("\"nodes\": {\"node-a\": [0], \"node-b\": [1]}"), std::string::npos) << json;
    EXPECT_NE(
        json.find(
            "{\"from\": \"node-b\", \"to\": \"node-a\", \"expected\": 4, \"heard\": 3, \"delivery\": 0.75"),
        std::string::npos)
        << json;
}

TEST(RunSummary, SteadyStateBeaconsAreEachAgentsReceivedBetweenItsFirstSettledAndLastTelemetryPerTick) {
    const auto telemetryOf = [](unsigned tick, std::uint64_t received) {
        msg::Telemetry t;
        t.tick(tick);
        t.beacons_received(received);
        return t;
    };
    EXPECT_FALSE(steadyStateBeaconsPerTick({}, {}));
    std::map<std::uint32_t, msg::Telemetry> atSteadyState{{0, telemetryOf(50, 1000)},
                                                          {1, telemetryOf(60, 400)}};
    std::map<std::uint32_t, msg::Telemetry> last{{0, telemetryOf(200, 2500)}, {1, telemetryOf(160, 900)}};
    // 1500 beacons in 150 ticks, 500 in 100 ticks
    EXPECT_DOUBLE_EQ(*steadyStateBeaconsPerTick(atSteadyState, last), 10.0 + 5.0);
    // a robot's later process counts afresh: left out, as is one heard only once since
    last[1] = telemetryOf(160, 20);
    atSteadyState[2] = telemetryOf(190, 7);
    last[2] = atSteadyState[2];
    EXPECT_DOUBLE_EQ(*steadyStateBeaconsPerTick(atSteadyState, last), 10.0);
    last.erase(0);
    EXPECT_FALSE(steadyStateBeaconsPerTick(atSteadyState, last));
}

/// A 12-robot run of 250 ticks that covered 36.31 % with `alive` robots at the end.
record::RunSummary runOf12(int alive) {
    record::RunSummary s;
    s.agents = 12;
    s.alive = alive;
    s.ticks = 250;
    s.final.coverageRate = 0.3631;
    return s;
}

TEST(RunSummary, TheLastLineSaysWhenTheRunConvergedAndHowFarItRanAfter) {
    record::RunSummary s = runOf12(11);
    EXPECT_EQ(endOfRunLine(s), "ended at tick 250; coverage 36.31 %, 11 of 12 agents alive");
    s.convergenceTick = 80;
    EXPECT_EQ(endOfRunLine(s),
              "converged at tick 80, ran to tick 250; coverage 36.31 %, 11 of 12 agents alive")
        << "once said \"converged at tick 250\" where summary.json said 80";
    s.ticks = 80;
    EXPECT_EQ(endOfRunLine(s), "converged at tick 80; coverage 36.31 %, 11 of 12 agents alive");
}

TEST(RunSummary, ARunThatEndedBeforeARestartedMonitorHeardEveryRobotAgainSaysWhich) {
    record::RunSummary s = runOf12(12);
    s.continuity = record::RecordContinuity{1, 0, 12, {3, 7}};
    EXPECT_EQ(endOfRunLine(s),
              "ended at tick 250; coverage 36.31 %, 12 of 12 agents alive; not heard since the monitor "
              "restarted, so known only from before it: robots 3, 7");
    const std::string json = record::summaryJson(s);
    EXPECT_NE(json.find("\"unheard_since_restart\": [3, 7]"), std::string::npos) << json;
}

TEST(RunSummary, SkippedTicksAreSaidAsAShareOfTheAgentsTicks) {
    record::RunSummary s;
    s.agents = 12;
    s.ticks = 300;
    s.tickMs = 100;
    EXPECT_FALSE(hostLagWarning(s)) << "a simulated run has no network figures";
    s.network.emplace();
    EXPECT_FALSE(hostLagWarning(s)) << "none skipped";
    s.network->loopOverruns = 5;
    const std::optional<std::string> lag = hostLagWarning(s);
    ASSERT_TRUE(lag);
    EXPECT_EQ(*lag,
              "agents fell behind their 100 ms period and skipped 5 of their 3600 ticks (0.14 %); this run's "
              "figures include that (summary.json: loop_overruns)");
}

}  // namespace
}  // namespace swarm::monitor
