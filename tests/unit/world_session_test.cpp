// The world's session on ports and a clock of the test's own: joins, a refused join, a held id freed by its
// holder's leaving, a swarm that does not assemble, the area's change and a failure on the run's clock, and a
// restarted world resuming its run. In milliseconds, without processes or DDS.
#include "swarm/world/world_session.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "session_test_support.hpp"
#include "swarm/app/exit_code.hpp"
#include "test_support.hpp"

namespace swarm::world {
namespace {

namespace fs = std::filesystem;

using test::kBootNs;
using test::kMs;
using test::participant;
using test::ScriptedClock;

/// What the session said, and the joins and deposits the test has it hear.
class RecordingPorts final : public WorldPorts {
  public:
    void sendControl(const msg::RunControl& control) override { controls.push_back(control); }
    void sendTile(const msg::AreaTile& tile) override { tiles.push_back(tile); }
    void sendAssignment(const msg::Assignment& assignment) override { assignments.push_back(assignment); }
    void sendPheromoneTile(const msg::PheromoneTile&) override {}
    std::vector<HeardJoin> takeJoins() override { return std::exchange(joins, {}); }
    std::vector<HeardDeposit> takeDeposits() override { return {}; }
    const dds::Presence& presence() const override { return here; }

    /// Participant `from` on the domain, asking to be robot `id` and hearing its start neighbours.
    void join(std::uint32_t id, std::uint8_t from) {
        here.arrived(participant(from));
        msg::JoinRequest j;
        j.requested_id(id);
        j.token("token-" + std::to_string(from));
        j.start_neighbours(1);
        j.start_neighbours_heard(1);
        j.heard_by_monitor(true);
        joins.push_back({j, participant(from)});
    }

    std::vector<msg::RunControl> controls;
    std::vector<msg::AreaTile> tiles;
    std::vector<msg::Assignment> assignments;
    std::vector<HeardJoin> joins;
    dds::Presence here;
};

/// The session's ports, which it owns and ends with: they pass everything to the test's, which stay.
class PortsOfTheTest final : public WorldPorts {
  public:
    explicit PortsOfTheTest(RecordingPorts& to) : to_(to) {}
    void sendControl(const msg::RunControl& control) override { to_.sendControl(control); }
    void sendTile(const msg::AreaTile& tile) override { to_.sendTile(tile); }
    void sendAssignment(const msg::Assignment& assignment) override { to_.sendAssignment(assignment); }
    void sendPheromoneTile(const msg::PheromoneTile& tile) override { to_.sendPheromoneTile(tile); }
    std::vector<HeardJoin> takeJoins() override { return to_.takeJoins(); }
    std::vector<HeardDeposit> takeDeposits() override { return to_.takeDeposits(); }
    const dds::Presence& presence() const override { return to_.presence(); }

  private:
    RecordingPorts& to_;
};

/// A world session's run on the test's ports by `clock`, as WorldApp runs one on DDS and the wall clock.
struct WorldUnderTest {
    WorldOptions options;
    std::unique_ptr<RecordingPorts> ports = std::make_unique<RecordingPorts>();

    int run(ScriptedClock& clock) {
        const WorldPortsMaker make = [&](const dds::NetworkOptions&, bool) {
            return core::Result<std::unique_ptr<WorldPorts>>(
                std::unique_ptr<WorldPorts>(std::make_unique<PortsOfTheTest>(*ports)));
        };
        return runWorldSession(options, make, clock);
    }

    /// Robots 0 and 1 (participants 1 and 2) ask to join at `atNs`, each hearing its start neighbours.
    void bothJoinAt(ScriptedClock& clock, long long atNs) {
        clock.at(atNs, [this] {
            ports->join(0, 1);
            ports->join(1, 2);
        });
    }
};

/// The first run control that started the run, or nullptr when none did.
const msg::RunControl* firstRunning(const std::vector<msg::RunControl>& controls) {
    const auto running = std::find_if(controls.begin(), controls.end(), [](const msg::RunControl& c) {
        return c.state() == msg::RunState::RUNNING;
    });
    return running != controls.end() ? &*running : nullptr;
}

/// Two robots on the circle for `ticks` ticks, tick 0 half a second after the swarm has assembled.
WorldOptions twoRobots(const fs::path& scenario, int ticks) {
    WorldOptions o;
    o.network.domain = 7;
    o.network.runId = "run-test";
    o.scenarioPath = scenario.string();
    o.overrides.agents = 2;
    o.overrides.maxTicks = ticks;
    o.startDelaySeconds = 0.5;
    o.joinTimeoutSeconds = 2;
    return o;
}

/// The circle, with its area spreading at tick 2 and one robot failing at tick 3.
fs::path changingCircle(const fs::path& dir) {
    const fs::path path = dir / "changing.textproto";
    std::ofstream(path) << "name: \"changing\"\nmap: \"" << test::sourcePath("maps/circle.pgm") << "\"\n"
                        << "agents: 2\nseed: 1\n"
                        << "dynamics { events: 1 first_tick: 2 every_ticks: 1 steps_per_event: 1 "
                           "grow_probability: 0.5 }\n"
                        << "failure { tick: 3 count: 1 }\n";
    return path;
}

TEST(WorldSession, TwoRobotsJoinTheRunStartsOnceTheyHaveAssembledRunsItsTicksAndStops) {
    ScriptedClock clock;
    WorldUnderTest world{twoRobots(test::sourcePath("scenarios/circle.textproto"), 5)};
    world.bothJoinAt(clock, kBootNs + 100 * kMs);
    EXPECT_EQ(world.run(clock), app::kExitOk);
    const RecordingPorts& p = *world.ports;
    ASSERT_EQ(p.assignments.size(), 2u);
    EXPECT_EQ(p.assignments[0].agent_id(), 0u);
    EXPECT_EQ(dds::SenderKey(p.assignments[0].participant()), participant(1));
    EXPECT_EQ(p.assignments[1].agent_id(), 1u);
    EXPECT_FALSE(p.tiles.empty()) << "the area, for late joiners too";
    ASSERT_GE(p.controls.size(), 3u);
    EXPECT_EQ(p.controls.front().state(), msg::RunState::WAITING);
    EXPECT_EQ(p.controls.front().run_id(), "run-test");
    const msg::RunControl* running = firstRunning(p.controls);
    ASSERT_NE(running, nullptr);
    // Joined at 100 ms (taken at the next 10 ms poll), tick 0 half a second later.
    EXPECT_NEAR(static_cast<double>(running->start_ns() - kBootNs), 600.0 * kMs, 20.0 * kMs);
    EXPECT_EQ(p.controls.back().state(), msg::RunState::STOPPED);
    // Ticks 0 to 5 at 100 ms, then the linger: the session ends when the run has, not before.
    EXPECT_GE(clock.nowNs(), running->start_ns() + 600 * kMs);
}

TEST(WorldSession, AJoinAsAnIdTheRunDoesNotHaveIsRefusedAndCountedInTheRunControl) {
    ScriptedClock clock;
    WorldUnderTest world{twoRobots(test::sourcePath("scenarios/circle.textproto"), 3)};
    clock.at(kBootNs + 100 * kMs, [&] {
        world.ports->join(0, 1);
        world.ports->join(5, 9);
        world.ports->join(1, 2);
    });
    EXPECT_EQ(world.run(clock), app::kExitOk);
    const RecordingPorts& p = *world.ports;
    EXPECT_EQ(p.assignments.size(), 2u) << "robots 0 and 1 only";
    const int unknownId = static_cast<int>(dds::SampleFault::UnknownId);
    EXPECT_EQ(p.controls.back().rejected_at_world()[unknownId], 1u);
}

TEST(WorldSession, AnIdHeldByAParticipantStillHereWaitsAndIsGivenOnceItsHolderHasLeft) {
    ScriptedClock clock;
    WorldUnderTest world{twoRobots(test::sourcePath("scenarios/circle.textproto"), 3)};
    clock.at(kBootNs + 100 * kMs, [&] {
        world.ports->join(0, 1);
        world.ports->join(0, 3);  // a second participant asking to be robot 0
    });
    clock.at(kBootNs + 300 * kMs, [&] { world.ports->here.left(participant(1)); });
    clock.at(kBootNs + 400 * kMs, [&] {
        world.ports->join(1, 2);
        world.ports->join(0, 3);  // robot 0 now, it says again what it hears, as an agent does
    });
    EXPECT_EQ(world.run(clock), app::kExitOk);
    const RecordingPorts& p = *world.ports;
    ASSERT_EQ(p.assignments.size(), 3u);
    EXPECT_EQ(dds::SenderKey(p.assignments[1].participant()), participant(3)) << "robot 0, its holder gone";
    EXPECT_EQ(p.assignments[1].agent_id(), 0u);
    const int impersonation = static_cast<int>(dds::SampleFault::Impersonation);
    EXPECT_EQ(p.controls.back().rejected_at_world()[impersonation], 1u);
}

TEST(WorldSession, ASwarmThatDoesNotAssembleWithinTheJoinTimeoutFailsAndStopsTheRun) {
    ScriptedClock clock;
    WorldUnderTest world{twoRobots(test::sourcePath("scenarios/circle.textproto"), 3)};
    clock.at(kBootNs + 100 * kMs, [&] { world.ports->join(0, 1); });
    EXPECT_EQ(world.run(clock), app::kExitFailure);
    const RecordingPorts& p = *world.ports;
    EXPECT_EQ(p.controls.back().state(), msg::RunState::STOPPED);
    EXPECT_EQ(firstRunning(p.controls), nullptr) << "never started";
    EXPECT_GE(clock.nowNs(), kBootNs + 2000 * kMs) << "the join timeout";
}

TEST(WorldSession, TheAreaChangesAndARobotFailsAtTheirTicksOnTheRunsClock) {
    const fs::path dir = test::scratchDir("world-changes");
    ScriptedClock clock;
    WorldUnderTest world{twoRobots(changingCircle(dir), 6)};
    world.bothJoinAt(clock, kBootNs + 100 * kMs);
    long long startNs = 0;
    std::size_t tilesAtTick1 = 0;
    clock.at(kBootNs + 100 * kMs + 500 * kMs + 150 * kMs, [&] {  // tick 1 of the run
        tilesAtTick1 = world.ports->tiles.size();
        startNs = world.ports->controls.back().start_ns();
    });
    EXPECT_EQ(world.run(clock), app::kExitOk);
    const RecordingPorts& p = *world.ports;
    ASSERT_GT(startNs, 0);
    ASSERT_GT(p.tiles.size(), tilesAtTick1) << "the changed tiles, sent at tick 2";
    EXPECT_TRUE(std::all_of(p.tiles.begin() + static_cast<long>(tilesAtTick1), p.tiles.end(),
                            [](const msg::AreaTile& t) { return t.map_version() == 1; }));
    EXPECT_TRUE(std::all_of(p.tiles.begin(), p.tiles.begin() + static_cast<long>(tilesAtTick1),
                            [](const msg::AreaTile& t) { return t.map_version() == 0; }));
    EXPECT_EQ(p.controls.back().failed_agents().size(), 1u) << "the failure of tick 3, in the run control";
}

TEST(WorldSession, AWorldStartedAgainAfterACrashResumesTheRunWithItsClockAndJoins) {
    const fs::path dir = test::scratchDir("world-resume");
    WorldOptions options = twoRobots(changingCircle(dir), 200);
    options.statePath = (dir / "world.state").string();
    const fs::path kept = dir / "kept.state";
    ScriptedClock first;
    WorldUnderTest world{options};
    world.bothJoinAt(first, kBootNs + 100 * kMs);
    // A crash at tick 5 leaves the state file; a stop removes it (nothing left to resume).
    first.at(kBootNs + 1100 * kMs, [&] {
        fs::copy_file(options.statePath, kept);
        first.requestStop();
    });
    world.run(first);
    const msg::RunControl* running = firstRunning(world.ports->controls);
    ASSERT_NE(running, nullptr);
    ASSERT_FALSE(fs::exists(options.statePath));
    fs::copy_file(kept, options.statePath);

    ScriptedClock second(kBootNs + 3000 * kMs);  // started again 2 s after the crash
    WorldUnderTest again{options};
    EXPECT_EQ(again.run(second), app::kExitOk);
    const RecordingPorts& p = *again.ports;
    ASSERT_FALSE(p.controls.empty());
    EXPECT_EQ(p.controls.front().state(), msg::RunState::RUNNING) << "resumed, not waiting again";
    EXPECT_EQ(p.controls.front().run_id(), "run-test");
    EXPECT_EQ(p.controls.front().start_ns(), running->start_ns()) << "the run's own clock";
    EXPECT_EQ(p.controls.front().failed_agents().size(), 1u) << "the failure of tick 3, replayed";
    EXPECT_TRUE(p.assignments.empty()) << "the joins are the state's, not asked again";
    EXPECT_TRUE(std::all_of(p.tiles.begin(), p.tiles.end(), [](const msg::AreaTile& t) {
        return t.map_version() == 1;
    })) << "the area as changed at tick 2";
    EXPECT_EQ(p.controls.back().state(), msg::RunState::STOPPED);
}

}  // namespace
}  // namespace swarm::world
