// The agent's session on ports and a clock of the test's own: a robot that joins, beacons until tick 0, ticks
// and ends with the world's stop; a stranger's stop that it does not obey; a join the world never answers,
// made again as a new participant. In milliseconds, without processes or DDS.
#include "swarm/agent/agent_session.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "swarm/app/exit_code.hpp"
#include "swarm/core/pgm.hpp"
#include "swarm/dds/area_tiles.hpp"
#include "session_test_support.hpp"
#include "test_support.hpp"

namespace swarm::agent {
namespace {

using test::kBootNs;
using test::kMs;
using test::participant;
using test::ScriptedClock;

const std::string kRunId = "run-test";
constexpr long long kStartNs = kBootNs + 1'000 * kMs;  // tick 0

/// What the test has the agent hear, and what the agent said, through whichever of its ports. It stays with
/// the test; the session owns the ports it is handed.
struct Airwaves {
    explicit Airwaves(ScriptedClock& c) : clock(c) {}

    ScriptedClock& clock;
    dds::HeardState state;
    dds::Presence here;
    std::vector<msg::JoinRequest> joins;
    std::vector<dds::SenderKey> joinsFrom;
    std::vector<msg::Beacon> beacons;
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
    std::vector<dds::Heard<msg::Beacon>> takeBeacons() override { return {}; }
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

/// The world of kRunId for a run of one robot on the circle: what it says, each at its time on the test's
/// clock.
class WorldScript {
  public:
    WorldScript(Airwaves& air, int maxTicks) : air_(air), maxTicks_(maxTicks) {}

    static dds::SenderKey world() { return dds::worldPrefix(kRunId, 0); }

    /// The run, its area and, once the agent has asked, robot 0 for the participant that asked; tick 0 at
    /// kStartNs.
    void announcesAt(long long atNs) {
        air_.clock.at(atNs, [this] {
            air_.here.arrived(world());
            says(control(msg::RunState::WAITING), world());
            auto area = core::loadPgm(test::sourcePath("maps/circle.pgm"));
            ASSERT_TRUE(area) << area.error();
            for (const msg::AreaTile& tile : dds::cutTiles(area.value(), 0)) {
                air_.state.tiles.push_back({tile, world(), air_.clock.nowNs()});
            }
        });
        air_.clock.at(atNs + 50 * kMs, [this] { assignRobot0(); });
        air_.clock.at(kStartNs - 200 * kMs, [this] { says(control(msg::RunState::RUNNING), world()); });
    }

    void stopsAt(long long atNs) {
        air_.clock.at(atNs, [this] { says(control(msg::RunState::STOPPED), world()); });
    }

    void says(const msg::RunControl& control, const dds::SenderKey& from) {
        air_.state.controls.push_back({control, from, air_.clock.nowNs()});
    }

    msg::RunControl control(msg::RunState state) const {
        return test::circleRunControl(kRunId, 1, maxTicks_, state, kStartNs);
    }

  private:
    void assignRobot0() {
        ASSERT_FALSE(air_.joinsFrom.empty()) << "the agent asked to join";
        msg::Assignment a;
        a.agent_id(0);
        a.participant(air_.joinsFrom.front());
        a.token(air_.joins.front().token());
        air_.state.assignments.push_back({a, world(), air_.clock.nowNs()});
    }

    Airwaves& air_;
    int maxTicks_;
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
    world.stopsAt(kStartNs + 12 * 100 * kMs - 50 * kMs);  // before tick 12 begins
    EXPECT_EQ(agent.run(), app::kExitOk);
    ASSERT_FALSE(agent.air.joins.empty());
    EXPECT_EQ(agent.air.joins.front().requested_id(), 0u);
    const std::vector<long long> ticks = agent.beaconTicks();
    ASSERT_FALSE(ticks.empty());
    EXPECT_TRUE(std::is_sorted(ticks.begin(), ticks.end())) << "one beacon a tick, in order";
    EXPECT_GE(std::count(ticks.begin(), ticks.end(), 0), 2) << "assembly beacons before tick 0, and tick 0's";
    EXPECT_EQ(ticks.back(), 11) << "the last tick before the stop";
    EXPECT_TRUE(std::all_of(agent.air.beacons.begin(), agent.air.beacons.end(),
                            [](const msg::Beacon& b) { return b.agent_id() == 0; }));
    ASSERT_FALSE(agent.air.telemetry.empty());
    EXPECT_EQ(agent.air.telemetry.front().agent_id(), 0u);
    EXPECT_EQ(agent.air.portsMade, 1);
    EXPECT_LT(clock.nowNs(), kStartNs + 13 * 100 * kMs) << "it ended with the stop, not its max seconds";
}

TEST(AgentSession, AStrangersStopIsRefusedAndTheRobotTicksOnUntilTheWorldsOwn) {
    ScriptedClock clock;
    AgentUnderTest agent(clock);
    WorldScript world(agent.air, 50);
    world.announcesAt(kBootNs + 100 * kMs);
    clock.at(kStartNs + 3 * 100 * kMs - 50 * kMs, [&] {
        agent.air.here.arrived(participant(9));
        world.says(world.control(msg::RunState::STOPPED), participant(9));
    });
    world.stopsAt(kStartNs + 12 * 100 * kMs - 50 * kMs);  // telemetry goes out once in 10 ticks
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
    EXPECT_EQ(agent.air.joinsFrom.back(), participant(static_cast<std::uint8_t>(19 + agent.air.portsMade)))
        << "the last join from the last participant";
    EXPECT_TRUE(agent.air.beacons.empty()) << "no robot without the world's id";
}

}  // namespace
}  // namespace swarm::agent
