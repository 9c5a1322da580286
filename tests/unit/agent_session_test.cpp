// The agent's session on ports and a clock of the test's own: a robot that joins, beacons until tick 0, ticks
// and ends with the world's stop; a start neighbour heard and said to the world; a stranger's stop that it
// does not obey; a join the world never answers, made again as a new participant; a process started again
// that takes its robot back. In milliseconds, without processes or DDS.
#include "swarm/agent/agent_session.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "session_test_support.hpp"
#include "swarm/agent/start_position.hpp"
#include "swarm/app/exit_code.hpp"
#include "swarm/core/pgm.hpp"
#include "swarm/dds/area_tiles.hpp"
#include "swarm/dds_process/run_scenario.hpp"
#include "test_support.hpp"

namespace swarm::agent {
namespace {

using test::kBootNs;
using test::kMs;
using test::participant;
using test::ScriptedClock;

const std::string kRunId = "run-test";
constexpr long long kStartNs = kBootNs + 1'500 * kMs;  // tick 0
constexpr long long kTickNs = 100 * kMs;               // circleRunControl's

/// A process crashing at a moment of the test's.
struct Crash {};

core::AreaGrid circle() {
    auto loaded = core::loadPgm(test::sourcePath("maps/circle.pgm"));
    EXPECT_TRUE(loaded) << loaded.error();
    return loaded ? loaded.value() : core::AreaGrid(1, 1);
}

/// What the test has the agent hear, and what the agent said, through whichever of its ports. It stays with
/// the test; the session owns the ports it is handed.
struct Airwaves {
    explicit Airwaves(ScriptedClock& c) : clock(c) {}

    ScriptedClock& clock;
    dds::HeardState state;
    dds::Presence here;
    std::vector<msg::JoinRequest> joins;
    std::vector<dds::SenderKey> joinsFrom;
    std::vector<dds::Heard<msg::Beacon>> heard;  ///< the neighbours' beacons
    std::vector<msg::Beacon> beacons;            ///< its own
    std::vector<msg::Telemetry> telemetry;
    int portsMade = 0;
};

class PortsOfTheTest final : public AgentPorts {
  public:
    PortsOfTheTest(Airwaves& air, dds::SenderKey key) : air_(air), key_(key) { air_.here.arrived(key); }
    ~PortsOfTheTest() override { air_.here.left(key_); }

    dds::SenderKey key() const override { return key_; }
    const dds::Presence& presence() const override { return air_.here; }
    dds::HeardState takeState() override { return std::exchange(air_.state, {}); }
    bool controlWaiting() const override { return !air_.state.controls.empty(); }
    void waitForState(long long timeoutNs) override { air_.clock.sleepUntil(air_.clock.nowNs() + timeoutNs); }
    void sendJoin(const msg::JoinRequest& request) override {
        air_.joins.push_back(request);
        air_.joinsFrom.push_back(key_);
    }
    void openBeacons(double, std::size_t) override {}
    core::Status followRobots(std::span<const core::Vec2>, long long) override { return {}; }
    void sendBeacon(std::size_t, const msg::Beacon& beacon) override { air_.beacons.push_back(beacon); }
    std::vector<dds::Heard<msg::Beacon>> takeBeacons() override { return std::exchange(air_.heard, {}); }
    void takeMailboxes() override {}
    void sendTelemetry(const msg::Telemetry& telemetry) override { air_.telemetry.push_back(telemetry); }
    MonitorMatch monitorMatch() const override { return {true, true}; }
    core::Status makeTelemetryWriterAgain() override { return {}; }
    core::Status makeEveryBeaconWriterAgain() override { return {}; }
    core::Status openPheromone() override { return {}; }
    std::vector<dds::Heard<msg::PheromoneTile>> takePheromoneTiles() override { return {}; }
    void sendDeposit(const msg::PheromoneDeposit&) override {}

  private:
    Airwaves& air_;
    dds::SenderKey key_;
};

/// The world of kRunId for a run of `agents` robots on the circle: what it says, each at its time on the
/// test's clock.
class WorldScript {
  public:
    WorldScript(Airwaves& air, int maxTicks, std::uint32_t agents = 1)
        : air_(air), maxTicks_(maxTicks), agents_(agents) {}

    static dds::SenderKey world() { return dds::worldPrefix(kRunId, 0); }

    /// The run, its area and, once the agent has asked, robot 0 for the participant that asked; tick 0 at
    /// kStartNs, `atNs` at least 100 ms before the run control that says so.
    void announcesAt(long long atNs) {
        air_.clock.at(atNs, [this] {
            air_.here.arrived(world());
            says(control(msg::RunState::WAITING), world());
            sendArea();
        });
        air_.clock.at(atNs + 50 * kMs, [this] { assignRobot0(); });
        // A second before tick 0, as the world's default start delay: more than an assembly beacon's period,
        // so the agent has heard it by tick 0.
        air_.clock.at(kStartNs - 1'000 * kMs, [this] { says(control(msg::RunState::RUNNING), world()); });
    }

    /// What a participant that comes once the run is under way hears of it, and robot 0 for it once it asks.
    void runningForALateJoiner() {
        says(control(msg::RunState::RUNNING), world());
        sendArea();
        air_.clock.at(air_.clock.nowNs() + 50 * kMs, [this] { assignRobot0(); });
    }

    /// Robot `id` is participant `holder`'s.
    void assign(std::uint32_t id, const dds::SenderKey& holder, const std::string& token) {
        msg::Assignment a;
        a.agent_id(id);
        a.participant(holder);
        a.token(token);
        air_.state.assignments.push_back({a, world(), air_.clock.nowNs()});
    }

    void stopsAt(long long atNs) {
        air_.clock.at(atNs, [this] { says(control(msg::RunState::STOPPED), world()); });
    }

    void says(const msg::RunControl& control, const dds::SenderKey& from) {
        air_.state.controls.push_back({control, from, air_.clock.nowNs()});
    }

    msg::RunControl control(msg::RunState state) const {
        return test::circleRunControl(kRunId, agents_, maxTicks_, state, kStartNs);
    }

  private:
    void sendArea() {
        for (const msg::AreaTile& tile : dds::cutTiles(circle(), 0)) {
            air_.state.tiles.push_back({tile, world(), air_.clock.nowNs()});
        }
    }
    /// To the participant that asked last.
    void assignRobot0() {
        ASSERT_FALSE(air_.joinsFrom.empty()) << "the agent asked to join";
        assign(0, air_.joinsFrom.back(), air_.joins.back().token());
    }

    Airwaves& air_;
    int maxTicks_;
    std::uint32_t agents_;
};

/// An agent session for robot 0 of kRunId on the test's ports, as AgentApp runs one on DDS and the wall
/// clock. Its participants are 20, 21, ... in the order it makes them.
struct AgentUnderTest {
    AgentOptions options;
    Airwaves air;

    explicit AgentUnderTest(ScriptedClock& clock) : air(clock) {
        options.network.domain = 7;
        options.network.runId = kRunId;
        options.ids = {0};
        options.maxSeconds = 20;
    }

    int run() {
        const AgentPortsMaker make = [&](const dds::NetworkOptions&, const std::string&) {
            const auto key = participant(static_cast<std::uint8_t>(20 + air.portsMade++));
            return core::Result<std::unique_ptr<AgentPorts>>(
                std::unique_ptr<AgentPorts>(std::make_unique<PortsOfTheTest>(air, key)));
        };
        return runAgentSession(options, make, air.clock);
    }

    /// The ticks of its beacons, in the order sent.
    std::vector<long long> beaconTicks() const {
        std::vector<long long> ticks;
        for (const msg::Beacon& b : air.beacons) {
            ticks.push_back(b.tick());
        }
        return ticks;
    }
};

TEST(AgentSession, JoinsBeaconsUntilTickZeroTicksOnTheRunsClockAndEndsWithTheWorldsStop) {
    ScriptedClock clock;
    AgentUnderTest agent(clock);
    WorldScript world(agent.air, 50);
    world.announcesAt(kBootNs + 100 * kMs);
    world.stopsAt(kStartNs + 12 * kTickNs - 50 * kMs);  // before tick 12 begins
    EXPECT_EQ(agent.run(), app::kExitOk);
    ASSERT_FALSE(agent.air.joins.empty());
    EXPECT_EQ(agent.air.joins.front().requested_id(), 0u);
    const std::vector<long long> ticks = agent.beaconTicks();
    ASSERT_FALSE(ticks.empty());
    EXPECT_GE(std::count(ticks.begin(), ticks.end(), 0), 2) << "assembly beacons before tick 0, and tick 0's";
    const auto firstTicked = std::find_if(ticks.begin(), ticks.end(), [](long long t) { return t > 0; });
    std::vector<long long> oneATick(11);
    std::iota(oneATick.begin(), oneATick.end(), 1);
    EXPECT_EQ(std::vector<long long>(firstTicked, ticks.end()), oneATick)
        << "then one beacon a tick, ticks 1 to 11: the last before the stop";
    EXPECT_TRUE(std::all_of(agent.air.beacons.begin(), agent.air.beacons.end(),
                            [](const msg::Beacon& b) { return b.agent_id() == 0; }));
    ASSERT_FALSE(agent.air.telemetry.empty());
    EXPECT_EQ(agent.air.telemetry.front().agent_id(), 0u);
    EXPECT_EQ(agent.air.portsMade, 1);
    EXPECT_LT(clock.nowNs(), kStartNs + 13 * kTickNs) << "it ended with the stop, not its max seconds";
}

TEST(AgentSession, HearsAStartNeighbourBeforeTickZeroAndTellsTheWorld) {
    ScriptedClock clock;
    AgentUnderTest agent(clock);
    WorldScript world(agent.air, 50, 47);
    auto parsed = app::scenarioOfRun(world.control(msg::RunState::WAITING));
    ASSERT_TRUE(parsed) << parsed.error();
    config::ScenarioSpec spec = std::move(parsed).value();
    spec.map = circle();
    const std::vector<core::Vec2> starts = startPositions(spec);
    std::uint32_t neighbour = 0;
    for (std::uint32_t id = 1; id < starts.size() && neighbour == 0; ++id) {
        if ((starts[id] - starts[0]).norm() <= spec.robot.perceptionCells) {
            neighbour = id;
        }
    }
    ASSERT_NE(neighbour, 0u) << "robot 0 of the circle has a start neighbour";
    world.announcesAt(kBootNs + 100 * kMs);
    // With the run's announcement (an agent told its id is ready once it has the run control and the map):
    // the agent takes the beacon while the run still waits.
    clock.at(kBootNs + 100 * kMs, [&] {
        agent.air.here.arrived(participant(2));
        world.assign(neighbour, participant(2), "its-token");
    });
    clock.at(kBootNs + 100 * kMs, [&] {
        msg::Beacon b;
        b.agent_id(neighbour);
        b.x(starts[neighbour].x());
        b.y(starts[neighbour].y());
        b.seq(1);
        b.stamp_ns(clock.nowNs());
        agent.air.heard.push_back({b, participant(2), clock.nowNs()});
    });
    world.stopsAt(kStartNs + 2 * kTickNs - 50 * kMs);
    EXPECT_EQ(agent.run(), app::kExitOk);
    const std::vector<msg::JoinRequest>& joins = agent.air.joins;
    ASSERT_GE(joins.size(), 2u) << "its join, then what it hears";
    EXPECT_GE(joins.back().start_neighbours(), 1);
    EXPECT_EQ(joins.back().start_neighbours_heard(), 1) << "the neighbour's beacon, before tick 0";
    EXPECT_TRUE(std::none_of(joins.begin(), joins.end() - 1, [](const msg::JoinRequest& j) {
        return j.start_neighbours_heard() > 0;
    })) << "said once it was heard, not before";
}

TEST(AgentSession, AStrangersStopIsRefusedAndTheRobotTicksOnUntilTheWorldsOwn) {
    ScriptedClock clock;
    AgentUnderTest agent(clock);
    WorldScript world(agent.air, 50);
    world.announcesAt(kBootNs + 100 * kMs);
    clock.at(kStartNs + 3 * kTickNs - 50 * kMs, [&] {
        agent.air.here.arrived(participant(9));
        world.says(world.control(msg::RunState::STOPPED), participant(9));
    });
    world.stopsAt(kStartNs + 12 * kTickNs - 50 * kMs);  // telemetry goes out once in 10 ticks
    EXPECT_EQ(agent.run(), app::kExitOk);
    ASSERT_FALSE(agent.air.beacons.empty());
    EXPECT_EQ(agent.beaconTicks().back(), 11) << "ticked on past the stranger's stop before tick 3";
    ASSERT_FALSE(agent.air.telemetry.empty());
    const int foreignState = static_cast<int>(dds::SampleFault::ForeignState);
    const msg::Telemetry& last = agent.air.telemetry.back();
    EXPECT_EQ(last.samples_rejected()[foreignState], 1u) << "counted, in the robot's telemetry";
}

TEST(AgentSession, AJoinTheWorldNeverAnswersIsMadeAgainAsANewParticipantWithRejoinAfter) {
    ScriptedClock clock;
    AgentUnderTest agent(clock);
    agent.options.rejoinAfterSeconds = 1.0;
    agent.options.maxSeconds = 4.0;
    EXPECT_EQ(agent.run(), app::kExitOk) << "its max seconds, as a stop";
    EXPECT_GE(agent.air.portsMade, 2);
    ASSERT_GE(agent.air.joinsFrom.size(), 2u);
    EXPECT_EQ(agent.air.joinsFrom.front(), participant(20));
    EXPECT_TRUE(agent.air.here.hasLeft(participant(20))) << "the first participant went";
    EXPECT_EQ(agent.air.joinsFrom.back(), participant(static_cast<std::uint8_t>(19 + agent.air.portsMade)))
        << "the last join from the last participant";
    EXPECT_TRUE(agent.air.beacons.empty()) << "no robot without the world's id";
}

TEST(AgentSession, AProcessStartedAgainAfterACrashTakesItsRobotBackWhereItsLastBeaconPutIt) {
    ScriptedClock clock;
    AgentUnderTest agent(clock);
    agent.options.bodyDir = test::scratchDir("bodies").string();
    WorldScript world(agent.air, 50);
    world.announcesAt(kBootNs + 100 * kMs);
    clock.at(kStartNs + 20 * kTickNs + 60 * kMs, [] { throw Crash{}; });
    EXPECT_THROW(agent.run(), Crash);
    ASSERT_FALSE(agent.air.beacons.empty());
    const msg::Beacon first = agent.air.beacons.front();
    const msg::Beacon last = agent.air.beacons.back();
    ASSERT_EQ(last.tick(), 20u);
    ASSERT_GT(std::hypot(last.x() - first.x(), last.y() - first.y()), 0.5) << "the robot moved";

    agent.air.beacons.clear();
    world.runningForALateJoiner();
    world.stopsAt(kStartNs + 25 * kTickNs - 50 * kMs);
    EXPECT_EQ(agent.run(), app::kExitOk);
    ASSERT_FALSE(agent.air.beacons.empty());
    EXPECT_EQ(agent.air.portsMade, 2);
    // Its first beacon is of its first tick's move, from where its body was.
    const msg::Beacon again = agent.air.beacons.front();
    const double fromBody = std::hypot(again.x() - last.x(), again.y() - last.y());
    const double fromStart = std::hypot(again.x() - first.x(), again.y() - first.y());
    EXPECT_LT(fromBody, 0.5 * fromStart) << "from its body, not its start";
    EXPECT_GT(again.tick(), 20u) << "on the run's clock";
}

}  // namespace
}  // namespace swarm::agent
