// The monitor's session on ports and a clock of the test's own: a run heard, judged and written; a robot lost
// to silence and heard again; strangers' samples refused and counted; the area's change; a world that
// leaves for good; a participant made again on discovery servers; a late joiner and a late beacon; a monitor
// started again after a crash that continues the record. In milliseconds, without processes or DDS.
#include "swarm/monitor/monitor_session.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "session_test_support.hpp"
#include "swarm/app/exit_code.hpp"
#include "swarm/core/pgm.hpp"
#include "swarm/dds/area_tiles.hpp"
#include "test_support.hpp"

namespace swarm::monitor {
namespace {

namespace fs = std::filesystem;

using test::fileText;
using test::kBootNs;
using test::kMs;
using test::participant;
using test::ScriptedClock;

constexpr long long kTickNs = 100 * kMs;  // circleRunControl's
const std::string kRunId = "run-test";

/// What the test has the monitor hear. It stays with the test; the session owns the ports it is handed,
/// which take from it.
struct Airwaves {
    dds::HeardState state;
    std::vector<dds::Heard<msg::Beacon>> beacons;
    std::vector<dds::Heard<msg::Telemetry>> telemetry;
    dds::Presence here;
    int portsMade = 0;
};

class PortsOfTheTest final : public MonitorPorts {
  public:
    explicit PortsOfTheTest(Airwaves& air) : air_(air) {}
    dds::HeardState takeState() override { return std::exchange(air_.state, {}); }
    std::vector<dds::Heard<msg::Beacon>> takeBeacons() override { return std::exchange(air_.beacons, {}); }
    std::vector<dds::Heard<msg::Telemetry>> takeTelemetry() override {
        return std::exchange(air_.telemetry, {});
    }
    const dds::Presence& presence() const override { return air_.here; }

  private:
    Airwaves& air_;
};

/// A run of robots 0 and 1 (participants 1 and 2) on the circle, by the world of kRunId: what its world says
/// and its robots beacon, each at its time on the test's clock. Tick 0 is 500 ms after boot.
class RunScript {
  public:
    static constexpr long long kStartNs = kBootNs + 500 * kMs;

    RunScript(Airwaves& air, ScriptedClock& clock, int maxTicks)
        : air_(air), clock_(clock), maxTicks_(maxTicks), area_(circle()) {}

    static dds::SenderKey world() { return dds::worldPrefix(kRunId, 0); }
    const core::AreaGrid& area() const { return area_; }

    /// The world and both robots' participants arrive; the world announces the run, its area and the ids.
    void worldAnnouncesAt(long long atNs) {
        clock_.at(atNs, [this] {
            air_.here.arrived(world());
            air_.here.arrived(participant(1));
            air_.here.arrived(participant(2));
            worldSays(control(msg::RunState::WAITING));
            sendArea(0);
            assignBoth();
        });
        clock_.at(kStartNs - 100 * kMs, [this] { worldSays(control(msg::RunState::RUNNING)); });
    }

    /// Robot `id` beacons at each of the ticks [from, to] from where it stands, saying it has converged from
    /// tick `convergedFrom` on; each arrives `ageNs` after it was sent.
    void beacons(std::uint32_t id, int from, int to, int convergedFrom, long long ageNs = kMs) {
        for (int t = from; t <= to; ++t) {
            clock_.at(kStartNs + t * kTickNs + 10 * kMs, [this, id, t, convergedFrom, ageNs] {
                beaconOf(id, t, participant(static_cast<std::uint8_t>(id + 1)), t >= convergedFrom, ageNs);
            });
        }
    }

    /// A beacon for robot `id` of tick `tick` from participant `from`, where robot `id` stands, sent
    /// `ageNs` before it arrives now.
    void beaconOf(std::uint32_t id, int tick, const dds::SenderKey& from, bool converged,
                  long long ageNs = kMs) {
        msg::Beacon b;
        b.agent_id(id);
        b.x(id == 0 ? 40.0 : 60.0);
        b.y(50.0);
        b.tick(static_cast<std::uint32_t>(tick));
        b.seq(static_cast<std::uint32_t>(tick + 1));
        b.stamp_ns(clock_.nowNs() - ageNs);
        b.converged(converged);
        air_.beacons.push_back({b, from, clock_.nowNs()});
    }

    /// What a participant that comes once the run is under way hears of it (durable state).
    void stateForALateJoiner() {
        worldSays(control(msg::RunState::RUNNING));
        sendArea(0);
        assignBoth();
    }

    /// Robots 0 and 1 are participants 1's and 2's.
    void assignBoth() {
        for (std::uint32_t id = 0; id < 2; ++id) {
            msg::Assignment a;
            a.agent_id(id);
            a.participant(participant(static_cast<std::uint8_t>(id + 1)));
            air_.state.assignments.push_back({a, world(), clock_.nowNs()});
        }
    }

    /// The world's tiles of the area as it is now, as version `version`.
    void sendArea(std::uint32_t version) {
        for (const msg::AreaTile& tile : dds::cutTiles(area_, version)) {
            air_.state.tiles.push_back({tile, world(), clock_.nowNs()});
        }
    }
    core::AreaGrid& changeArea() { return area_; }

    void worldSays(const msg::RunControl& control) {
        air_.state.controls.push_back({control, world(), clock_.nowNs()});
    }

    msg::RunControl control(msg::RunState state) const {
        return test::circleRunControl(kRunId, 2, maxTicks_, state, kStartNs);
    }

  private:
    static core::AreaGrid circle() {
        auto loaded = core::loadPgm(test::sourcePath("maps/circle.pgm"));
        EXPECT_TRUE(loaded) << loaded.error();
        return loaded ? loaded.value() : core::AreaGrid(1, 1);
    }

    Airwaves& air_;
    ScriptedClock& clock_;
    int maxTicks_;
    core::AreaGrid area_;
};

/// A monitor session's run on the test's ports by `clock`, as MonitorApp runs one on DDS and the wall clock.
struct MonitorUnderTest {
    MonitorOptions options;
    Airwaves air;

    explicit MonitorUnderTest(const fs::path& outDir) {
        options.network.domain = 7;
        options.network.runId = kRunId;
        options.outDir = outDir.string();
        options.progress = false;
        options.maxSeconds = 60;
        options.lostAfterMs = 300;
    }

    int run(ScriptedClock& clock) {
        const MonitorPortsMaker make = [&](const dds::NetworkOptions&) {
            ++air.portsMade;
            return core::Result<std::unique_ptr<MonitorPorts>>(
                std::unique_ptr<MonitorPorts>(std::make_unique<PortsOfTheTest>(air)));
        };
        return runMonitorSession(options, make, clock);
    }

    std::string events() const { return fileText(fs::path(options.outDir) / "events.log"); }
    std::string summary() const { return fileText(fs::path(options.outDir) / "summary.json"); }
};

/// Each test: a monitor on the test's ports and clock, and the run its world announces 50 ms after boot.
class MonitorSession : public ::testing::Test {
  protected:
    RunScript& announcedRun(int maxTicks) {
        run_.emplace(monitor.air, clock, maxTicks);
        run_->worldAnnouncesAt(kBootNs + 50 * kMs);
        return *run_;
    }

    ScriptedClock clock;
    MonitorUnderTest monitor{test::scratchDir("monitor")};

  private:
    std::optional<RunScript> run_;
};

/// Where `what` first comes in `text`, or npos.
std::size_t at(const std::string& text, const std::string& what) {
    return text.find(what);
}

TEST_F(MonitorSession, HearsTwoRobotsJudgesTheirConvergenceAndWritesTheRunDirectory) {
    RunScript& run = announcedRun(8);
    run.beacons(0, 0, 8, 2);
    run.beacons(1, 0, 8, 3);
    EXPECT_EQ(monitor.run(clock), app::kExitOk);
    const std::string events = monitor.events();
    EXPECT_NE(at(events, "join agent=0"), std::string::npos) << events;
    EXPECT_NE(at(events, "all_joined agents=2"), std::string::npos) << events;
    EXPECT_NE(at(events, "tick=3 converged alive=2"), std::string::npos) << "both say so from tick 3\n"
                                                                         << events;
    EXPECT_NE(at(events, "end converged"), std::string::npos) << events;
    EXPECT_EQ(at(events, "lost agent"), std::string::npos) << events;
    EXPECT_NE(at(monitor.summary(), "\"convergence_tick\": 3"), std::string::npos) << monitor.summary();
    EXPECT_TRUE(fs::exists(fs::path(monitor.options.outDir) / "final_positions.csv"));
    EXPECT_FALSE(fs::exists(fs::path(monitor.options.outDir) / "monitor.state")) << "the summary holds it";
}

TEST_F(MonitorSession, ARobotSilentForLostAfterIsLostAndJoinsAgainWhenItIsHeard) {
    RunScript& run = announcedRun(14);
    run.beacons(0, 0, 14, 99);
    run.beacons(1, 0, 3, 99);
    run.beacons(1, 9, 14, 99);  // silent for 500 ms: lost after 300
    EXPECT_EQ(monitor.run(clock), app::kExitOk);
    const std::string events = monitor.events();
    const std::size_t lost = at(events, "lost agent=1 reason=silent");
    ASSERT_NE(lost, std::string::npos) << events;
    EXPECT_NE(events.find("rejoin agent=1", lost), std::string::npos) << events;
    EXPECT_EQ(at(events, "lost agent=0"), std::string::npos) << events;
    EXPECT_NE(at(events, "end not_converged"), std::string::npos) << events;
}

TEST_F(MonitorSession, AStrangersBeaconsAndRunControlAreRefusedCountedAndChangeNothing) {
    RunScript& run = announcedRun(8);
    run.beacons(0, 0, 8, 2);
    run.beacons(1, 0, 8, 2);
    const dds::SenderKey stranger = participant(9);
    clock.at(RunScript::kStartNs + 250 * kMs, [&] {
        monitor.air.here.arrived(stranger);
        run.beaconOf(0, 2, stranger, false);  // robot 0 is participant 1's
        msg::RunControl stop = run.control(msg::RunState::STOPPED);
        monitor.air.state.controls.push_back({stop, stranger, clock.nowNs()});
    });
    EXPECT_EQ(monitor.run(clock), app::kExitOk) << "the stranger's STOPPED did not end the run";
    const std::string summary = monitor.summary();
    EXPECT_NE(at(summary, "\"impersonation\": 1"), std::string::npos) << summary;
    EXPECT_NE(at(summary, "\"foreign_state\": 1"), std::string::npos) << summary;
    EXPECT_NE(at(monitor.events(), "tick=2 converged alive=2"), std::string::npos)
        << "robot 0's own beacon of tick 2 says converged, the stranger's does not\n"
        << monitor.events();
    EXPECT_EQ(at(monitor.events(), "world stopped the run"), std::string::npos) << monitor.events();
}

TEST_F(MonitorSession, TheAreaTheWorldChangesIsRecordedAsANewVersionFromItsTick) {
    RunScript& run = announcedRun(8);
    run.beacons(0, 0, 8, 99);
    run.beacons(1, 0, 8, 99);
    int insideBefore = 0;
    clock.at(RunScript::kStartNs + 4 * kTickNs + 20 * kMs, [&] {
        core::AreaGrid& area = run.changeArea();
        insideBefore = area.insideCount();
        area.setLevel({0, 0}, 1);  // the corner, outside the circle, joins the area
        run.sendArea(1);
    });
    EXPECT_EQ(monitor.run(clock), app::kExitOk);
    const std::string events = monitor.events();
    ASSERT_GT(insideBefore, 0);
    EXPECT_NE(at(events, "map version=1 area_cells=" + std::to_string(insideBefore + 1)), std::string::npos)
        << events;
    // The sample of tick 3 is of the area before, tick 4's of the new one (metrics.csv ends a row with
    // area_cells,area_version).
    const std::string metrics = fileText(fs::path(monitor.options.outDir) / "metrics.csv");
    const std::string before = "," + std::to_string(insideBefore) + ",0\n";
    const std::string after = "," + std::to_string(insideBefore + 1) + ",1\n";
    const auto rowOf = [&](int tick) {
        const std::size_t start = metrics.find("\n" + std::to_string(tick) + ",");
        return start == std::string::npos ? std::string()
                                          : metrics.substr(start, metrics.find('\n', start + 1) - start + 1);
    };
    EXPECT_TRUE(rowOf(3).ends_with(before)) << metrics;
    EXPECT_TRUE(rowOf(4).ends_with(after)) << metrics;
    EXPECT_TRUE(fs::exists(fs::path(monitor.options.outDir) / "areas" / "v1.pgm"));
}

TEST_F(MonitorSession, AWorldThatLeavesForGoodLeavesTheRunUnjudgedAndItEndsFailedByItsClock) {
    RunScript& run = announcedRun(8);
    run.beacons(0, 0, 8, 5);
    run.beacons(1, 0, 8, 5);
    clock.at(RunScript::kStartNs + 3 * kTickNs, [&] { monitor.air.here.left(RunScript::world()); });
    EXPECT_EQ(monitor.run(clock), app::kExitFailure);
    const std::string events = monitor.events();
    EXPECT_NE(at(events, "world_gone"), std::string::npos) << events;
    EXPECT_EQ(at(events, "converged alive"), std::string::npos) << "no verdict while the world is gone\n"
                                                                << events;
    EXPECT_NE(at(events, "run over by the clock"), std::string::npos) << events;
    EXPECT_GE(clock.nowNs(), RunScript::kStartNs + 8 * kTickNs + 5'000 * kMs) << "the stop's grace";
}

TEST_F(MonitorSession, OnDiscoveryServersARobotNotHeardAgainMakesTheParticipantAgainWhichHearsIt) {
    monitor.options.network.discoveryServers = {"127.0.0.1:11811"};
    RunScript& run = announcedRun(100);
    run.beacons(0, 0, 100, 99);
    run.beacons(1, 0, 3, 99);
    // Robot 1 is heard again only once the monitor has new ports: what a server's dispose leaves a client.
    clock.at(RunScript::kStartNs + 4 * kTickNs, [&] {
        for (int t = 4; t <= 100; ++t) {
            clock.at(RunScript::kStartNs + t * kTickNs + 10 * kMs, [&, t] {
                if (monitor.air.portsMade > 1) {
                    run.beaconOf(1, t, participant(2), false);
                }
            });
        }
    });
    EXPECT_EQ(monitor.run(clock), app::kExitOk);
    EXPECT_EQ(monitor.air.portsMade, 2);
    const std::string events = monitor.events();
    const std::size_t madeAgain = at(events, "participant made again robots_unheard=1");
    ASSERT_NE(madeAgain, std::string::npos) << events;
    EXPECT_LT(at(events, "lost agent=1 reason=silent"), madeAgain) << events;
    EXPECT_NE(events.find("rejoin agent=1", madeAgain), std::string::npos) << events;
}

/// The number after `"key": ` in `json`, or NaN.
double jsonNumber(const std::string& json, const std::string& key) {
    const std::size_t at = json.find("\"" + key + "\": ");
    return at == std::string::npos ? std::nan("") : std::stod(json.substr(at + key.size() + 4));
}

TEST_F(MonitorSession, ARobotFirstHeardAfterTickZeroJoinsLateAndALateBeaconsAgeIsCounted) {
    RunScript& run = announcedRun(8);
    run.beacons(0, 0, 4, 99);
    run.beacons(0, 5, 8, 99, 250 * kMs);  // late by 250 ms from tick 5 on: 4 of its 9 beacons
    run.beacons(1, 3, 8, 99);             // first heard at tick 3
    EXPECT_EQ(monitor.run(clock), app::kExitOk);
    const std::string events = monitor.events();
    EXPECT_NE(at(events, "join agent=1 late=1"), std::string::npos) << events;
    EXPECT_EQ(at(events, "join agent=0 late=1"), std::string::npos) << events;
    const std::string summary = monitor.summary();
    EXPECT_NEAR(jsonNumber(summary, "beacon_age_p50_ms"), 1.0, 1e-6) << summary;
    EXPECT_NEAR(jsonNumber(summary, "beacon_age_p99_ms"), 250.0, 1e-6) << "the late ones\n" << summary;
    EXPECT_EQ(at(events, "lost agent"), std::string::npos) << "late is not lost\n" << events;
}

/// A process crashing at a moment of the test's.
struct Crash {};

TEST_F(MonitorSession, AMonitorStartedAgainAfterACrashContinuesTheRecordAndSaysSo) {
    RunScript& run = announcedRun(12);
    run.beacons(0, 0, 12, 9);  // converged after the crash: the circle stops at convergence
    run.beacons(1, 0, 12, 9);
    clock.at(RunScript::kStartNs + 6 * kTickNs + 30 * kMs, [] { throw Crash{}; });  // tick 5 sampled
    EXPECT_THROW(monitor.run(clock), Crash);
    ASSERT_FALSE(fs::exists(fs::path(monitor.options.outDir) / "summary.json"));

    monitor.air.beacons.clear();
    run.stateForALateJoiner();
    monitor.options.resume = true;
    EXPECT_EQ(monitor.run(clock), app::kExitOk);
    EXPECT_EQ(monitor.air.portsMade, 2);
    const std::string events = monitor.events();
    EXPECT_NE(at(events, "monitor restarted restarts=1 record_until_tick=5"), std::string::npos) << events;
    EXPECT_NE(at(events, "tick=9 converged alive=2"), std::string::npos) << "judged by the new one\n"
                                                                         << events;
    EXPECT_NE(at(events, "end converged"), std::string::npos) << events;
    const std::string summary = monitor.summary();
    EXPECT_NE(at(summary, "\"monitor_restarts\": 1"), std::string::npos) << summary;
    EXPECT_NE(at(summary, "\"convergence_tick\": 9"), std::string::npos) << summary;
    // One row a tick, as if the monitor had not died: it was dead for less than one.
    const std::string metrics = fileText(fs::path(monitor.options.outDir) / "metrics.csv");
    for (int tick = 0; tick <= 9; ++tick) {
        EXPECT_NE(metrics.find("\n" + std::to_string(tick) + ","), std::string::npos) << tick << "\n"
                                                                                      << metrics;
    }
    EXPECT_EQ(std::count(metrics.begin(), metrics.end(), '\n'), 1 + 10)
        << "the header, then ticks 0 to 9 once";
}

}  // namespace
}  // namespace swarm::monitor
