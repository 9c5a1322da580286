// The agent's parts, each without DDS: hear (BeaconIntake, BeaconCounters), report (beaconOf, telemetryOf),
// the tick schedule and the start position. AgentApp only wires them to DDS.
#include <gtest/gtest.h>

#include <array>

#include "swarm/agent/beacon_counters.hpp"
#include "swarm/agent/beacon_intake.hpp"
#include "swarm/agent/join_step.hpp"
#include "swarm/agent/reports.hpp"
#include "swarm/agent/start_hearing.hpp"
#include "swarm/agent/start_position.hpp"
#include "swarm/agent/tick_schedule.hpp"
#include "swarm/core/controllers.hpp"
#include "swarm/schedule/schedule.hpp"
#include "test_support.hpp"

using swarm::agent::BeaconCounters;
using swarm::core::Beacon;
using swarm::core::Vec2;

namespace {
Beacon numbered(std::uint32_t from, std::uint64_t seq, long long stampNs = 0) {
    Beacon b;
    b.from = from;
    b.seq = seq;
    b.stampNs = stampNs;
    return b;
}
}  // namespace

TEST(BeaconCounters, CountsWhatArrivedItsAgeAndTheGapsRightAfterHearingASender) {
    BeaconCounters c;
    c.delivered(numbered(1, 1, 1'000'000'000), 10, 1'120'000'000);  // 120 ms old
    c.delivered(numbered(1, 2), 11, 0);
    c.delivered(numbered(1, 5), 12, 0);  // 3 and 4 lost
    EXPECT_EQ(c.received, 3u);
    EXPECT_EQ(c.lost, 2u);
    EXPECT_DOUBLE_EQ(c.ageSumMs, 120.0);
}

TEST(BeaconCounters, ALongSilenceIsNoLossAndNeitherIsABeaconThatWasNeverForUs) {
    BeaconCounters c;
    c.delivered(numbered(1, 1), 10, 0);
    c.delivered(numbered(1, 30), 10 + BeaconCounters::kLossWindowTicks + 1, 0);  // away, then back
    c.notForUs(numbered(2, 1), 20);
    c.notForUs(numbered(2, 2), 21);  // out of range for two beacons, then in range
    c.delivered(numbered(2, 3), 22, 0);
    c.delivered(numbered(1, 29), 23, 0);  // older than what we had: no gap, no going back
    c.delivered(numbered(1, 31), 24, 0);
    EXPECT_EQ(c.lost, 0u);
    EXPECT_EQ(c.received, 5u);
}

namespace {

swarm::dds::SenderKey participant(std::uint8_t n) {
    swarm::dds::SenderKey key{};
    key.fill(n);
    return key;
}

swarm::msg::Beacon beaconFrom(std::uint32_t id, std::uint64_t seq, double x, long long tick) {
    swarm::msg::Beacon b;
    b.agent_id(id);
    b.seq(seq);
    b.tick(static_cast<std::uint32_t>(tick));
    b.x(x);
    b.y(50.0);
    return b;
}

/// Robot 0 of a run of 4 on a 100-cell map, its neighbours' participants 1..3 as the world assigned them.
struct Hearing {
    swarm::core::Perception perception{
        0, swarm::core::RobotParams{}, swarm::core::NoiseParams{}, swarm::core::LinkParams{}, {}, 100.0};
    swarm::dds::Roster roster{{1, participant(1)}, {2, participant(2)}, {3, participant(3)}};
    swarm::dds::Refusals refusals;
    BeaconCounters counters;
    swarm::agent::BeaconIntake intake{
        0, swarm::dds::BeaconCheck::forRun(100, 100, 0.2, 4), perception, roster, refusals, counters};
    swarm::core::Rng rng{1, 0};
};

}  // namespace

TEST(BeaconIntake, OffersANeighboursBeaconOnceAndRefusesAndCountsWhatCannotBeBelieved) {
    using swarm::agent::Heard;
    Hearing h;
    const Vec2 here(50, 50);
    EXPECT_EQ(h.intake.take(beaconFrom(0, 1, 50, 5), participant(9), 5, here, h.rng), Heard::Own);
    EXPECT_EQ(h.intake.take(beaconFrom(1, 7, 55, 5), participant(1), 5, here, h.rng), Heard::Offered);
    // The same beacon through the other cell's writer of a neighbour changing cells.
    EXPECT_EQ(h.intake.take(beaconFrom(1, 7, 55, 5), participant(1), 5, here, h.rng), Heard::Repeat);
    EXPECT_EQ(h.intake.take(beaconFrom(2, 3, 55, 5), participant(1), 5, here, h.rng), Heard::Refused);
    EXPECT_EQ(h.intake.take(beaconFrom(3, 3, 55, 9), participant(3), 5, here, h.rng), Heard::Refused);
    EXPECT_EQ(h.refusals.of(swarm::dds::SampleFault::Impersonation), 1u);
    EXPECT_EQ(h.refusals.of(swarm::dds::SampleFault::BadTick), 1u);
    // Beyond the perception range of 20: heard by the radio, never on our link.
    EXPECT_EQ(h.intake.take(beaconFrom(3, 4, 80, 5), participant(3), 5, here, h.rng), Heard::NotForUs);
    std::vector<swarm::core::Perceived> perceived;
    h.perception.perceive(here, 6, h.rng, perceived);
    ASSERT_EQ(perceived.size(), 1u);
    EXPECT_EQ(perceived[0].id, 1u);
}

TEST(BeaconIntake, ARestartedNeighbourIsANewParticipantWhoseNumberingStartsAgain) {
    using swarm::agent::Heard;
    Hearing h;
    EXPECT_EQ(h.intake.take(beaconFrom(1, 40, 55, 5), participant(1), 5, {50, 50}, h.rng), Heard::Offered);
    h.roster.assign(1, participant(4));  // the world gave robot 1 to its new process
    EXPECT_EQ(h.intake.take(beaconFrom(1, 1, 55, 6), participant(4), 6, {50, 50}, h.rng), Heard::Offered);
}

TEST(BeaconIntake, ScreeningBeforeTickZeroChecksAndCountsAsTakingDoesButOffersNothing) {
    using swarm::agent::Heard;
    Hearing h;
    EXPECT_EQ(h.intake.screen(beaconFrom(0, 1, 50, 0), participant(9), 0), Heard::Own);
    EXPECT_EQ(h.intake.screen(beaconFrom(1, 1, 55, 0), participant(1), 0), Heard::Believed);
    EXPECT_EQ(h.intake.screen(beaconFrom(2, 1, 55, 0), participant(1), 0), Heard::Refused);
    EXPECT_EQ(h.refusals.of(swarm::dds::SampleFault::Impersonation), 1u);
    std::vector<swarm::core::Perceived> perceived;
    h.perception.perceive({50, 50}, 0, h.rng, perceived);
    EXPECT_TRUE(perceived.empty());
    EXPECT_EQ(h.intake.take(beaconFrom(1, 1, 55, 0), participant(1), 0, {50, 50}, h.rng), Heard::Offered)
        << "screened, the beacon is still new to the intake";
}

TEST(StartHearing, CountsTheRobotsThatStartWithinDMaxHeardAndKeepsTheNewestBeaconOfEach) {
    // Robot 0 at (50, 50) with d_max 20: robots 1 (15 away) and 3 (20 away) start within it, 2 does not.
    const std::vector<Vec2> starts{{50, 50}, {65, 50}, {80, 50}, {50, 70}};
    swarm::agent::StartHearing hearing(0, starts[0], starts, 20.0);
    EXPECT_EQ(hearing.neighbours(), 2u);
    EXPECT_EQ(hearing.neighboursHeard(), 0u);
    hearing.heard(beaconFrom(1, 1, 65, 0), participant(1));
    hearing.heard(beaconFrom(1, 2, 65, 0), participant(1));
    hearing.heard(beaconFrom(2, 1, 80, 0), participant(2));
    EXPECT_EQ(hearing.neighboursHeard(), 1u) << "robot 1 twice, and 2 is no start neighbour";
    hearing.heard(beaconFrom(3, 1, 50, 0), participant(3));
    EXPECT_EQ(hearing.neighboursHeard(), 2u);
    const auto kept = hearing.takeKept();
    ASSERT_EQ(kept.size(), 3u) << "every robot heard goes to the first tick, start neighbour or not";
    EXPECT_EQ(kept[0].message.agent_id(), 1u);
    EXPECT_EQ(kept[0].message.seq(), 2u) << "the newest";
    EXPECT_EQ(kept[0].from, participant(1));
    EXPECT_TRUE(hearing.takeKept().empty());
    EXPECT_EQ(hearing.neighboursHeard(), 2u) << "handing the beacons on forgets nothing heard";
}

TEST(JoinStep, ItsRequestSaysHowManyOfItsStartNeighboursItHears) {
    swarm::agent::JoinStep join("host:1:2", 4u, 0, std::nullopt);
    const swarm::msg::JoinRequest first = join.request();
    EXPECT_EQ(first.start_neighbours(), -1) << "its start is not known before it has joined";
    const swarm::msg::JoinRequest later = join.request(5, 3);
    EXPECT_EQ(later.token(), "host:1:2");
    EXPECT_EQ(later.requested_id(), 4);
    EXPECT_EQ(later.start_neighbours(), 5);
    EXPECT_EQ(later.start_neighbours_heard(), 3u);
}

TEST(Reports, TheBeaconAndTheTelemetrySayWhatTheRobotAndItsCountersHold) {
    swarm::core::Robot robot(5, {10, 20}, swarm::core::RobotParams{}, swarm::core::DvfParams{}.make({}), 0.0);
    robot.move({0.1, -0.2}, swarm::core::AreaGrid(100, 100, 1));
    const auto beacon = swarm::agent::beaconOf(5, robot, 12, 99, 1234);
    EXPECT_EQ(beacon.agent_id(), 5u);
    EXPECT_EQ(beacon.tick(), 12u);
    EXPECT_EQ(beacon.seq(), 99u);
    EXPECT_EQ(beacon.stamp_ns(), 1234);
    EXPECT_DOUBLE_EQ(beacon.x(), 10.1);
    EXPECT_DOUBLE_EQ(beacon.vy(), -0.2);
    EXPECT_DOUBLE_EQ(beacon.state()[0], robot.controller().broadcast()[0]);  // DVF's d_alpha

    BeaconCounters counters;
    counters.delivered(numbered(1, 1, 0), 3, 40'000'000);
    counters.overruns = 2;
    swarm::dds::Refusals refusals;
    refusals.count(swarm::dds::SampleFault::OffMap, participant(7));
    swarm::dds::Refusals stateRefusals;  // the process's own, added to its first robot's
    stateRefusals.count(swarm::dds::SampleFault::OffMap, participant(8));
    const auto t =
        swarm::agent::telemetryOf({5, 30, 12.5, 4, {{0, 3}}}, counters, refusals.plus(stateRefusals));
    EXPECT_EQ(t.agent_id(), 5u);
    EXPECT_EQ(t.tick(), 30u);
    EXPECT_DOUBLE_EQ(t.distance(), 12.5);
    EXPECT_EQ(t.neighbours_heard(), 4u);
    EXPECT_EQ(t.in_range_fresh(), 3u);
    EXPECT_EQ(t.beacons_received(), 1u);
    EXPECT_EQ(t.loop_overruns(), 2u);
    EXPECT_DOUBLE_EQ(t.beacon_age_sum_ms(), 40.0);
    EXPECT_EQ(t.samples_rejected()[static_cast<int>(swarm::dds::SampleFault::OffMap)], 2u);
}

TEST(Reports, TheTelemetrySaysByTheSendersNodeWhatTheRobotHeldFreshAndHowOldTheBeaconsWere) {
    BeaconCounters counters;
    Beacon near = numbered(1, 1, 1'000'000'000);
    near.node = 7;
    Beacon far = numbered(2, 1, 1'000'000'000);
    far.node = 9;
    counters.delivered(near, 3, 1'010'000'000);  // 10 ms old
    counters.delivered(far, 3, 1'030'000'000);   // 30 ms
    far.seq += 3;                                // two lost
    counters.delivered(far, 4, 1'050'000'000);   // 50 ms
    swarm::agent::RobotReport report{5, 30, 1.0, 3, {{9, 2}, {11, 1}}};
    const auto t = swarm::agent::telemetryOf(report, counters, {});
    EXPECT_EQ(t.in_range_fresh(), 3u) << "the fresh neighbours of every node";
    ASSERT_EQ(t.by_node().size(), 3u)
        << "nodes 7 (a beacon, none fresh now), 9 and 11 (fresh, no beacon yet)";
    EXPECT_EQ(t.by_node()[0].node(), 7u);
    EXPECT_EQ(t.by_node()[0].in_range_fresh(), 0u);
    EXPECT_EQ(t.by_node()[0].beacon_ages(), 1u);
    EXPECT_DOUBLE_EQ(t.by_node()[0].beacon_age_sum_ms(), 10.0);
    EXPECT_EQ(t.by_node()[1].node(), 9u);
    EXPECT_EQ(t.by_node()[1].in_range_fresh(), 2u);
    EXPECT_EQ(t.by_node()[1].beacon_ages(), 2u);
    EXPECT_DOUBLE_EQ(t.by_node()[1].beacon_age_sum_ms(), 80.0);
    EXPECT_EQ(t.by_node()[1].beacons_lost(), 2u);
    EXPECT_EQ(t.by_node()[0].beacons_lost(), 0u);
    EXPECT_EQ(t.by_node()[2].node(), 11u);
    EXPECT_EQ(t.by_node()[2].beacon_ages(), 0u);
}

TEST(TickSchedule, TheFirstTickIsTheNextToStartAndLateTicksAreSkippedAndCounted) {
    EXPECT_EQ(swarm::agent::firstTick(-20), 1);       // before the start: tick 1 (tick 0 is the placement)
    EXPECT_EQ(swarm::agent::firstTick(41), 42);       // a restarted robot joins at the next tick
    EXPECT_EQ(swarm::agent::nextTick(7, 7).tick, 8);  // on time
    EXPECT_EQ(swarm::agent::nextTick(7, 7).skipped, 0u);
    const auto late = swarm::agent::nextTick(7, 10);  // tick 7's work ended in tick 10
    EXPECT_EQ(late.tick, 11);
    EXPECT_EQ(late.skipped, 3u);
}

TEST(TickSchedule, ProcessesRunTheirTicksSpreadEvenlyOverTheFirstFortyPercentOfTheTick) {
    constexpr long long kTickNs = 100'000'000;
    std::array<int, 10> perFourMs{};
    for (std::uint32_t first = 0; first < 100; ++first) {
        const long long phase = swarm::agent::tickPhaseNs(first, kTickNs);
        ASSERT_GE(phase, 0);
        ASSERT_LT(phase, kTickNs * 4 / 10) << "a beacon of tick t goes out before the monitor samples it";
        ++perFourMs[static_cast<std::size_t>(phase / 4'000'000)];
    }
    for (const int n : perFourMs) {
        EXPECT_GE(n, 8);
        EXPECT_LE(n, 12);
    }
    EXPECT_EQ(swarm::agent::tickPhaseNs(7, kTickNs), swarm::agent::tickPhaseNs(7, kTickNs))
        << "the same each tick";
}

TEST(StartPosition, RobotsOfTheRunStartWhereTheWorldPlacesThemOthersInsideTheArea) {
    auto spec = swarm::config::loadScenario(swarm::test::sourcePath("scenarios/circle.textproto"));
    ASSERT_TRUE(spec) << spec.error();
    swarm::core::Rng world(spec.value().seed, swarm::schedule::kWorldStream);
    const auto placed = swarm::schedule::initialPositions(spec.value(), world);
    EXPECT_EQ(swarm::agent::startPosition(spec.value(), 3), placed[3]);
    const Vec2 beyond = swarm::agent::startPosition(spec.value(), 200);
    EXPECT_TRUE(spec.value().map.insideAt(beyond));
    EXPECT_EQ(swarm::agent::startPosition(spec.value(), 200), beyond);  // the robot's own stream: the same
}

TEST(JoinStep, WaitsForTheRunTheWholeMapAndItsIdThenIsReady) {
    using State = swarm::agent::JoinStep::State;
    swarm::agent::JoinStep joining("host:42:1", std::nullopt, 0, std::nullopt);
    EXPECT_EQ(joining.request().token(), "host:42:1");
    EXPECT_EQ(joining.request().requested_id(), -1);  // none: the world gives one
    std::optional<swarm::msg::RunControl> control;
    EXPECT_EQ(joining.state(control, false, 10), State::Waiting);
    control.emplace();
    control->state(swarm::msg::RunState::WAITING);
    EXPECT_EQ(joining.state(control, true, 10), State::Waiting);  // no id yet
    swarm::msg::Assignment other;
    other.token("host:43:1");
    other.agent_id(3);
    swarm::msg::Assignment ours;
    ours.token("host:42:1");
    ours.agent_id(7);
    joining.assigned({other});
    EXPECT_FALSE(joining.id());
    joining.assigned({other, ours});
    EXPECT_EQ(joining.id(), 7u);
    EXPECT_EQ(joining.state(control, false, 10), State::Waiting);  // the map is not all here
    EXPECT_EQ(joining.state(control, true, 10), State::Ready);
}

TEST(JoinStep, AStoppedRunEndsTheWaitAndSilenceGivesUpOnlyWithAPatience) {
    using State = swarm::agent::JoinStep::State;
    const long long second = 1'000'000'000;
    swarm::agent::JoinStep joining("t", 4u, 5 * second, swarm::agent::RejoinPatience{8.0, 1});
    EXPECT_EQ(joining.request().requested_id(), 4);
    EXPECT_EQ(joining.state(std::nullopt, false, 13 * second), State::Waiting);
    EXPECT_EQ(joining.state(std::nullopt, false, 13 * second + 1), State::GiveUp);
    swarm::msg::RunControl stopped;
    stopped.state(swarm::msg::RunState::STOPPED);
    EXPECT_EQ(joining.state(stopped, true, 10), State::RunOver);
    swarm::agent::JoinStep waitsForever("t", 4u, 0, std::nullopt);
    EXPECT_EQ(waitsForever.state(std::nullopt, false, 1000 * second), State::Waiting);
}

TEST(JoinStep, ARunWhoseSizeIsKnownIsGivenLongerForItsHandshakes) {
    using State = swarm::agent::JoinStep::State;
    const long long second = 1'000'000'000;
    swarm::agent::JoinStep joining("t", 4u, 0, swarm::agent::RejoinPatience{8.0, 1});
    swarm::msg::RunControl waiting;
    waiting.state(swarm::msg::RunState::WAITING);
    waiting.agents(100);
    EXPECT_EQ(joining.state(waiting, false, 30 * second), State::Waiting) << "8 s + 0.25 s x 100 robots";
    EXPECT_EQ(joining.state(waiting, false, 33 * second + 1), State::GiveUp);
    swarm::agent::JoinStep unknownRun("t", 4u, 0, swarm::agent::RejoinPatience{8.0, 1});
    EXPECT_EQ(unknownRun.state(std::nullopt, false, 20 * second, 48), State::Waiting)
        << "before the run is known, the participants discovered say how many handshakes are ahead";
    EXPECT_EQ(unknownRun.state(std::nullopt, false, 20 * second + 1, 48), State::GiveUp);
}

TEST(RejoinPatience, GrowsWithTheRunsRobotsAndDoublesWithEachAttempt) {
    const long long second = 1'000'000'000;
    EXPECT_EQ((swarm::agent::RejoinPatience{8.0, 1}.ns(0)), 8 * second);
    EXPECT_EQ((swarm::agent::RejoinPatience{8.0, 1}.ns(40)), 18 * second);
    EXPECT_EQ((swarm::agent::RejoinPatience{8.0, 2}.ns(40)), 36 * second);
    EXPECT_EQ((swarm::agent::RejoinPatience{8.0, 3}.ns(0)), 32 * second);
}

TEST(MonitorWatch, WaitsItsPatienceThenMakesAgainTheWriterTheMonitorHasNotMatched) {
    using Verdict = swarm::agent::MonitorWatch::Verdict;
    swarm::agent::MonitorWatch watch(/*sinceNs=*/1000, /*patienceNs=*/100);
    EXPECT_EQ(watch.observe(1099, false, true), Verdict::Wait);
    EXPECT_EQ(watch.observe(1100, false, true), Verdict::MakeTelemetryAgain);
    // As long again for the new writer.
    EXPECT_EQ(watch.observe(1150, false, true), Verdict::Wait);
    EXPECT_EQ(watch.observe(1200, false, true), Verdict::MakeTelemetryAgain);
    EXPECT_EQ(watch.observe(1201, true, true), Verdict::Heard);

    swarm::agent::MonitorWatch deafToBeacons(1000, 100);
    EXPECT_EQ(deafToBeacons.observe(1100, true, false), Verdict::MakeBeaconsAgain);
}

TEST(MonitorWatch, JoinsAgainWhenTheMonitorHearsNothingOfItsParticipant) {
    using Verdict = swarm::agent::MonitorWatch::Verdict;
    swarm::agent::MonitorWatch watch(1000, 100);
    EXPECT_EQ(watch.observe(1050, false, false), Verdict::Wait);
    EXPECT_EQ(watch.observe(1100, false, false), Verdict::JoinAgain);
}

TEST(MonitorWatch, AMonitorThatMatchedBothOnceIsHeardAfterItLeaves) {
    using Verdict = swarm::agent::MonitorWatch::Verdict;
    swarm::agent::MonitorWatch watch(1000, 100);
    EXPECT_EQ(watch.observe(1010, true, false), Verdict::Wait);
    EXPECT_EQ(watch.observe(1020, false, true), Verdict::Heard);
    EXPECT_EQ(watch.observe(5000, false, false), Verdict::Heard);
}

TEST(ParticipantMove, TheOldParticipantGoesOnceTheNewOneMatchesTheWorldAndTheRobotsAreSilentUntilTheGrant) {
    using Move = swarm::agent::ParticipantMove;
    using Step = Move::Step;
    Move move(/*sinceNs=*/0);
    EXPECT_FALSE(move.silent()) << "the old participant beacons on beside the new one";
    EXPECT_EQ(move.observe(10, false, true, false), Step::Wait);
    EXPECT_EQ(move.observe(20, true, true, false), Step::DropOld);
    EXPECT_TRUE(move.silent());
    EXPECT_EQ(move.silentSinceNs(), 20);
    EXPECT_EQ(move.observe(30, true, true, false), Step::Wait) << "the new one still sees the old one";
    EXPECT_EQ(move.observe(40, true, false, false), Step::AskAgain);
    EXPECT_EQ(move.observe(50, true, false, false), Step::Wait) << "the world has not answered yet";
    EXPECT_TRUE(move.silent());
    EXPECT_EQ(move.observe(60, true, false, true), Step::Done);
}

TEST(ParticipantMove, ANewParticipantThatDoesNotHearTheWorldInTimeIsGivenUp) {
    using Move = swarm::agent::ParticipantMove;
    using Step = Move::Step;
    Move move(1000);
    EXPECT_EQ(move.observe(1000 + Move::kHearWorldWaitNs - 1, false, true, false), Step::Wait);
    EXPECT_EQ(move.observe(1000 + Move::kHearWorldWaitNs, false, true, false), Step::GiveUp)
        << "a world across a cut would keep the robots silent until the heal";
    EXPECT_FALSE(move.silent()) << "the old participant beacons on";
}

TEST(ParticipantMove, TheOldOnesLeavingIsWaitedForNoLongerThanItsAllowance) {
    using Move = swarm::agent::ParticipantMove;
    using Step = Move::Step;
    Move move(0);
    EXPECT_EQ(move.observe(10, true, true, false), Step::DropOld);
    EXPECT_EQ(move.observe(10 + Move::kLeaveWaitNs - 1, true, true, false), Step::Wait);
    EXPECT_EQ(move.observe(10 + Move::kLeaveWaitNs, true, true, false), Step::AskAgain);
}
