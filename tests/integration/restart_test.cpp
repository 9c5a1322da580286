// When a process of a run dies: the launcher's answer and what the record says (docs/dds.md, "When a
// process dies"). Each test on its own DDS domain.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "swarm/config/scenario.hpp"
#include "swarm/launch/process_plan.hpp"
#include "swarm/record/run_record.hpp"
#include "swarm/sim/simulation.hpp"
#include "test_processes.hpp"

using namespace swarm_test;

namespace {

/// `text` without a last line that has no newline yet (a row being written).
std::string wholeLines(const std::string& text) {
    const auto end = text.rfind('\n');
    return end == std::string::npos ? "" : text.substr(0, end + 1);
}

/// Starts `swarm run circle` with 12 agents on `domain` into DIR/run (startCircleRun) and waits until the
/// monitor has recorded `ticks` ticks; the pid of swarm run, or -1 with what was seen in `log`.
pid_t startAndRecord(const fs::path& dir, int domain, std::size_t ticks, std::string& log) {
    const pid_t pid = startCircleRun(dir, 12, domain, "shm", log);
    const fs::path metrics = dir / "run" / "metrics.csv";
    const auto until = std::chrono::steady_clock::now() + 60s;
    while (pid > 0 && occurrences(readAll(metrics), "\n") < ticks + 1 &&
           std::chrono::steady_clock::now() < until) {
        std::this_thread::sleep_for(50ms);
    }
    return pid;
}

}  // namespace

TEST(ProcessDeath, AKilledMonitorIsRestartedAndContinuesTheRecordWithTheGapStated) {
    const fs::path dir = scratch("monitor-restart");
    std::string log;
    const pid_t pid = startAndRecord(dir, 78, 29, log);
    ASSERT_GT(pid, 0) << log;
    const fs::path run = dir / "run";
    const std::string before = wholeLines(readAll(run / "metrics.csv"));
    const pid_t monitor = theProcessWith({"swarm-monitor", "--domain 78"});
    ASSERT_GT(monitor, 0);
    kill(monitor, SIGKILL);

    EXPECT_EQ(waitFor(pid, 90s), 0) << readAll(dir / "swarm.log");
    EXPECT_NE(readAll(dir / "swarm.log").find("restarting it"), std::string::npos)
        << readAll(dir / "swarm.log");
    const std::string summary = readAll(run / "summary.json");
    EXPECT_EQ(jsonNumber(summary, "monitor_restarts"), 1) << summary;
    EXPECT_EQ(jsonNumber(summary, "alive"), 12) << summary;
    EXPECT_FALSE(std::isnan(jsonNumber(summary, "convergence_tick"))) << summary;
    // The same coverage as the run that was not disturbed (36.31 % with this seed; swarm sim 36.32 %).
    EXPECT_NEAR(jsonNumber(summary, "coverage_rate"), 0.3632, 0.01) << summary;

    // What the first monitor wrote is kept as it was, and the record reads back whole.
    const std::string after = readAll(run / "metrics.csv");
    EXPECT_EQ(after.substr(0, before.size()), before);
    const auto back = swarm::record::readRunDirectory(run.string());
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back.value().frames.size(), back.value().series.size());
    // The gap is stated as it is in the record: usually a second or two of ticks, none when the new monitor
    // came back within a tick (seen once: it sampled the very tick after the last one recorded).
    EXPECT_EQ(jsonNumber(summary, "ticks_missing"), swarm::record::ticksMissing(back.value().series))
        << summary;
    const std::string events = readAll(run / "events.log");
    EXPECT_EQ(occurrences(events, "monitor restarted restarts=1"), 1u) << events;
    EXPECT_EQ(occurrences(events, " run id="), 1u) << events;
    EXPECT_EQ(occurrences(events, " join agent="), 12u) << events;  // nobody joined twice
    EXPECT_FALSE(fs::exists(run / "monitor.state"));
    EXPECT_TRUE(processesWith({"--domain 78"}).empty());
}

/// While it lives, the kernel drops the UDP datagrams sent to one participant's unicast ports on loopback
/// (metatraffic and user data: discovery cannot complete with it, nothing reaches it); the rules go with it.
namespace {

/// Waits, at most 60 s, until the run's metrics.csv has `lines` lines (its header and a sample a tick).
void waitForMetricsLines(const fs::path& run, std::size_t lines) {
    const auto until = std::chrono::steady_clock::now() + 60s;
    while (occurrences(readAll(run / "metrics.csv"), "\n") < lines &&
           std::chrono::steady_clock::now() < until) {
        std::this_thread::sleep_for(50ms);
    }
}

}  // namespace

class DeafParticipant {
  public:
    DeafParticipant(int domain, int participantId) {
        // Fast DDS's well-known ports: 7400 + 250 domain, + 10 (metatraffic) or + 11 (user) + 2 id.
        const int base = 7400 + 250 * domain + 2 * participantId;
        for (const int port : {base + 10, base + 11}) {
            rules_.push_back("INPUT -i lo -p udp --dport " + std::to_string(port) + " -j DROP");
        }
        for (const std::string& rule : rules_) {
            inserted_ += std::system(("iptables -I " + rule + " 2>/dev/null").c_str()) == 0;
        }
    }
    ~DeafParticipant() { hearAgain(); }
    bool deaf() const { return inserted_ == rules_.size(); }
    void hearAgain() {
        for (; inserted_ > 0; --inserted_) {
            std::system(("iptables -D " + rules_[inserted_ - 1] + " 2>/dev/null").c_str());
        }
    }

  private:
    std::vector<std::string> rules_;
    std::size_t inserted_ = 0;
};

TEST(ProcessDeath, ARestartedMonitorThatTakesSecondsToHearTheSwarmAgainNeitherLosesNorJudgesIt) {
    // Seen on a loaded host: 1 s after a restart every robot was logged lost, four were heard again, and
    // the run was judged converged with 4 alive (exit 0). Here the restarted monitor (participant id 14 of
    // a 12-agent run, over UDP) hears nothing for its first 3 s, every robot alive and beaconing meanwhile.
    const fs::path dir = scratch("monitor-restart-deaf");
    const int domain = 90;
    DeafParticipant restarted(domain, swarm::launch::ParticipantIds{12}.restartedMonitor(1));
    if (!restarted.deaf()) {
        GTEST_SKIP() << "iptables could not drop loopback datagrams here (needs root and iptables)";
    }
    std::string log;
    const pid_t pid = startCircleRun(dir, 12, domain, "udp", log);
    ASSERT_GT(pid, 0) << log;
    const fs::path run = dir / "run";
    waitForMetricsLines(run, 31);
    const pid_t first = theProcessWith({"swarm-monitor", "--domain 90"});
    ASSERT_GT(first, 0);
    kill(first, SIGKILL);
    pid_t next = -1;
    const auto until = std::chrono::steady_clock::now() + 20s;
    while (next <= 0 && std::chrono::steady_clock::now() < until) {
        next = theProcessWith({"swarm-monitor", "--domain 90", "--resume"});
        std::this_thread::sleep_for(50ms);
    }
    ASSERT_GT(next, 0) << readAll(dir / "swarm.log");
    std::this_thread::sleep_for(3s);
    restarted.hearAgain();

    EXPECT_EQ(waitFor(pid, 90s), 0) << readAll(dir / "swarm.log");
    const std::string events = readAll(run / "events.log");
    const auto restartedAt = events.find("monitor restarted");
    ASSERT_NE(restartedAt, std::string::npos) << events;
    const std::string afterRestart = events.substr(restartedAt);
    EXPECT_EQ(occurrences(afterRestart, "lost agent="), 0u) << "no robot was lost: " << events;
    EXPECT_EQ(occurrences(afterRestart, "rejoin"), 0u) << events;
    const std::string summary = readAll(run / "summary.json");
    EXPECT_EQ(jsonNumber(summary, "alive"), 12) << summary;
    EXPECT_FALSE(std::isnan(jsonNumber(summary, "convergence_tick"))) << summary;
    EXPECT_NEAR(jsonNumber(summary, "coverage_rate"), 0.3632, 0.01) << summary;
    EXPECT_TRUE(processesWith({"--domain 90"}).empty());
}

TEST(ProcessDeath, ARunThatEndsBeforeARestartedMonitorHearsEveryRobotAgainIsNotPassedOffAsDone) {
    // Robots 3 and 7 stop (SIGSTOP) as the monitor of a 100-tick run is killed at about tick 20; the run ends
    // at most 8 s later, before the restarted monitor may give them up (10 s + 0.1 s per robot). Before, it
    // wrote a summary with all 12 alive, two of them where they stood before the restart, and exited 0.
    const fs::path dir = scratch("monitor-restart-run-ends");
    std::string log;
    const pid_t pid = startCircleRun(dir, 12, 92, "udp", log, 100);
    ASSERT_GT(pid, 0) << log;
    const fs::path run = dir / "run";
    waitForMetricsLines(run, 21);
    const pid_t stopped[] = {theProcessWith({"swarm-agent", "--domain 92", "--id 3 "}),
                             theProcessWith({"swarm-agent", "--domain 92", "--id 7 "})};
    const pid_t first = theProcessWith({"swarm-monitor", "--domain 92"});
    ASSERT_GT(first, 0);
    for (const pid_t agent : stopped) {
        ASSERT_GT(agent, 0);
        kill(agent, SIGSTOP);
    }
    kill(first, SIGKILL);
    const bool worldEnded =
        waitForLine(run / "logs" / "world.log", std::regex("world: run .* stopped"), 60s, log).has_value();
    for (const pid_t agent : stopped) {
        kill(agent, SIGCONT);
    }
    ASSERT_TRUE(worldEnded) << log;

    EXPECT_EQ(waitFor(pid, 60s), 1) << readAll(dir / "swarm.log");
    const std::string summary = readAll(run / "summary.json");
    EXPECT_NE(summary.find("\"unheard_since_restart\": [3, 7]"), std::string::npos) << summary;
    EXPECT_NE(readAll(dir / "swarm.log").find("known only from before it: robots 3, 7"), std::string::npos)
        << readAll(dir / "swarm.log");
    EXPECT_TRUE(processesWith({"--domain 92"}).empty());
}

TEST(ProcessDeath, AMonitorAndAgentsOnADiscoveryServerThatStillMissALostRobotMakeTheirParticipantsAgain) {
    // A discovery server disposes a participant whose lease ran out to every client (here: agent 3 stopped
    // for 13 s); on a cluster, a cut between the nodes does the same to a whole node's robots, and 2.9.1's
    // servers did not always announce them again (docs/orchestrators.md, "A cut between nodes"). The
    // monitor makes its participant again 5 s after the loss, and so does each agent whose robot lost robot 3
    // while it was surely in reach, 5 s after the server's dispose: they move their robots to the new
    // participant without being lost by the monitor or refused by anyone, and everyone hears robot 3 once it
    // is back; the run goes on to its end with all six.
    const fs::path dir = scratch("renewed-monitor");
    std::ofstream(dir / "long.textproto")
        << "name: \"long\"\nmap: \"" << kSource << "/maps/circle.pgm\"\nagents: 6\nseed: 3\nmax_ticks: 220\n"
        << "stop_at_convergence: false\n";
    const pid_t pid = spawnSwarm({"run", (dir / "long.textproto").string(), "--discovery-server", "--domain",
                                  "102", "--out", (dir / "run").string(), "--quiet", "--max-seconds", "120"},
                                 dir / "swarm.log");
    std::string log;
    ASSERT_TRUE(waitForLine(dir / "run" / "logs" / "world.log", std::regex("tick 0 in"), 60s, log)) << log;
    std::this_thread::sleep_for(4s);
    const pid_t agent = theProcessWith({"swarm-agent", "--domain 102", "--id 3 "});
    ASSERT_GT(agent, 0);
    kill(agent, SIGSTOP);
    ASSERT_TRUE(waitForLine(dir / "run" / "events.log", std::regex("participant made again robots_unheard=1"),
                            20s, log))
        << log;
    // The agents count from the server's dispose of robot 3's participant (its lease, 5 s), the monitor from
    // its silence (1 s): robot 3 stays stopped until a neighbour has made its participant again.
    const auto anAgentMoved = [&] {
        for (int id = 0; id < 6; ++id) {
            if (readAll(dir / "run" / "logs" / ("agent-" + std::to_string(id) + ".log"))
                    .find("making its participant again") != std::string::npos) {
                return true;
            }
        }
        return false;
    };
    for (int i = 0; i < 100 && !anAgentMoved(); ++i) {
        std::this_thread::sleep_for(200ms);
    }
    std::this_thread::sleep_for(2s);
    kill(agent, SIGCONT);
    EXPECT_EQ(waitFor(pid, 90s), 0) << readAll(dir / "swarm.log");
    const std::string events = readAll(dir / "run" / "events.log");
    EXPECT_EQ(occurrences(events, " lost agent="), 1u) << "only robot 3, not the ones heard again\n"
                                                       << events;
    EXPECT_NE(events.find("lost agent=3 reason=silent"), std::string::npos) << events;
    EXPECT_NE(events.find("rejoin agent=3"), std::string::npos) << events;
    const std::string summary = readAll(dir / "run" / "summary.json");
    EXPECT_EQ(jsonNumber(summary, "alive"), 6) << summary;
    EXPECT_EQ(summary.find("\"unheard_since_restart\": []") != std::string::npos, true) << summary;
    EXPECT_EQ(occurrences(summary, "\"impersonation\": 0"), 3u) << "no robot refused, anywhere: " << summary;
    int moved = 0;
    for (int id = 0; id < 6; ++id) {
        const std::string agentLog = readAll(dir / "run" / "logs" / ("agent-" + std::to_string(id) + ".log"));
        const std::size_t made = occurrences(agentLog, "making its participant again");
        EXPECT_LE(made, 1u) << "one loss, one new participant at most\n" << agentLog;
        EXPECT_EQ(occurrences(agentLog, "they beacon again"), made) << agentLog;
        moved += static_cast<int>(made);
    }
    EXPECT_GT(moved, 0) << "robot 3 stood within reach of another when it stopped";
    EXPECT_EQ(occurrences(readAll(dir / "run" / "logs" / "agent-3.log"), "making its participant again"), 0u)
        << "the stopped one lost nobody in reach: all had time to leave";
    EXPECT_TRUE(processesWith({"--domain 102"}).empty());
}

TEST(ProcessDeath, ARestartedMonitorThatCannotHearTheWorldEndsByItsClockAndSaysSo) {
    // Deaf from its restart at about tick 20 of 100: it never hears the world's STOPPED. It used to wait for
    // it until swarm run killed it ("the monitor had not finished 10 s after the world ended").
    const fs::path dir = scratch("monitor-restart-deaf-to-the-end");
    const int domain = 93;
    DeafParticipant restarted(domain, swarm::launch::ParticipantIds{12}.restartedMonitor(1));
    if (!restarted.deaf()) {
        GTEST_SKIP() << "iptables could not drop loopback datagrams here (needs root and iptables)";
    }
    std::string log;
    const pid_t pid = startCircleRun(dir, 12, domain, "udp", log, 100);
    ASSERT_GT(pid, 0) << log;
    const fs::path run = dir / "run";
    waitForMetricsLines(run, 21);
    const pid_t first = theProcessWith({"swarm-monitor", "--domain 93"});
    ASSERT_GT(first, 0);
    kill(first, SIGKILL);

    EXPECT_EQ(waitFor(pid, 60s), 1) << readAll(dir / "swarm.log");
    const std::string swarmLog = readAll(dir / "swarm.log");
    EXPECT_NE(swarmLog.find("the world's stop was not heard"), std::string::npos) << swarmLog;
    EXPECT_EQ(swarmLog.find("the monitor had not finished"), std::string::npos) << swarmLog;
    const std::string events = readAll(run / "events.log");
    EXPECT_NE(events.find("run over by the clock"), std::string::npos) << events;
    const std::string summary = readAll(run / "summary.json");
    EXPECT_EQ(jsonNumber(summary, "ticks_missing"), 100 - jsonNumber(summary, "ticks")) << summary;
    EXPECT_TRUE(processesWith({"--domain 93"}).empty());
}

TEST(ProcessDeath, AMonitorThatDiesAfterTheWorldHasEndedIsRestartedAndWritesTheSummaryFromItsRecord) {
    const fs::path dir = scratch("monitor-after-world");
    std::string log;
    const pid_t pid = startAndRecord(dir, 84, 30, log);
    ASSERT_GT(pid, 0) << log;
    const fs::path run = dir / "run";
    const pid_t monitor = theProcessWith({"swarm-monitor", "--domain 84"});
    ASSERT_GT(monitor, 0);
    // Frozen, it samples no more; the world runs the run out (150 ticks), says so and exits.
    kill(monitor, SIGSTOP);
    ASSERT_TRUE(waitForLine(run / "logs" / "world.log", std::regex("world: run .* stopped"), 60s, log))
        << log;
    std::this_thread::sleep_for(1500ms);  // the world's participant is gone with it
    const std::string before = wholeLines(readAll(run / "metrics.csv"));
    kill(monitor, SIGKILL);

    EXPECT_EQ(waitFor(pid, 60s), 0) << readAll(dir / "swarm.log");
    const std::string summary = readAll(run / "summary.json");
    EXPECT_EQ(jsonNumber(summary, "monitor_restarts"), 1) << summary;
    const std::string events = readAll(run / "events.log");
    EXPECT_NE(events.find("run over before this monitor started"), std::string::npos) << events;
    // Nothing was sampled after the world had gone: the record ends where the first monitor left it, and
    // the ticks from there to the run's end are said to be missing.
    EXPECT_EQ(readAll(run / "metrics.csv"), before);
    const auto back = swarm::record::readRunDirectory(run.string());
    ASSERT_TRUE(back) << back.error();
    const int lastTick = back.value().series.back().tick;
    EXPECT_EQ(jsonNumber(summary, "ticks"), lastTick) << summary;
    EXPECT_EQ(jsonNumber(summary, "ticks_missing"), 150 - lastTick) << summary;
    // The agents' counters and the world's come from what the first monitor had taken.
    EXPECT_GT(jsonNumber(summary, "beacons_received_by_agents"), 0) << summary;
    EXPECT_NE(summary.find("\"at_world\""), std::string::npos) << summary;
    for (const char* kept : {"monitor.state", "monitor.control", "monitor.telemetry"}) {
        EXPECT_FALSE(fs::exists(run / kept)) << kept;
    }
    EXPECT_TRUE(processesWith({"--domain 84"}).empty());
}

TEST(ProcessDeath, AKilledWorldIsRestartedAndResumesTheRunWhoseScheduleGoesOnAsInTheSimulator) {
    const fs::path dir = scratch("world-restart");
    // Every change comes after the world's death and restart (about 8 s from tick 20 on).
    std::ofstream(dir / "late.textproto")
        << "name: \"late\"\nmap: \"" << kSource << "/maps/star.pgm\"\nagents: 12\nseed: 4\nmax_ticks: 400\n"
        << "dynamics { events: 2 first_tick: 140 every_ticks: 20 grow_probability: 0.5 }\n"
        << "failure { tick: 170 count: 2 }\n";
    const auto spec = swarm::config::loadScenario((dir / "late.textproto").string());
    ASSERT_TRUE(spec) << spec.error();
    const auto simulated = swarm::sim::runScenario(spec.value(), {});

    const fs::path run = dir / "run";
    const pid_t pid = spawnSwarm({"run", (dir / "late.textproto").string(), "--domain", "79", "--out",
                                  run.string(), "--quiet", "--max-seconds", "120"},
                                 dir / "swarm.log");
    std::string log;
    const auto start = waitForLine(run / "logs" / "world.log", std::regex("tick 0 in ([0-9.]+) s"), 60s, log);
    ASSERT_TRUE(start.has_value()) << log;
    std::this_thread::sleep_for(std::chrono::duration<double>(std::stod((*start)[1]) + 2.0));
    const pid_t world = theProcessWith({"swarm-world", "--domain 79"});
    ASSERT_GT(world, 0);
    kill(world, SIGKILL);

    EXPECT_EQ(waitFor(pid, 120s), 0) << readAll(dir / "swarm.log");
    EXPECT_NE(readAll(dir / "swarm.log").find("restarting it, it resumes the run"), std::string::npos);
    EXPECT_NE(readAll(run / "logs" / "world.log").find("resumed at tick"), std::string::npos)
        << readAll(run / "logs" / "world.log");
    const std::string summary = readAll(run / "summary.json");
    const std::string events = readAll(run / "events.log");
    EXPECT_EQ(jsonNumber(summary, "world_restarts"), 1) << summary;
    EXPECT_LT(events.find(" world_gone"), events.find(" world restarted")) << events;
    // The same run went on: the area grew into the simulator's cells, the scheduled failures happened, and
    // nobody else was lost (the agents never noticed more than a pause).
    EXPECT_EQ(jsonNumber(summary, "area_cells"), simulated.summary.final.areaCells) << summary;
    EXPECT_NE(events.find("map version=2"), std::string::npos) << events;
    EXPECT_EQ(jsonNumber(summary, "alive"), 10) << summary;
    EXPECT_EQ(occurrences(events, " lost agent="), 2u) << events;
    EXPECT_EQ(occurrences(events, "reason=failed_by_scenario"), 2u) << events;
    EXPECT_EQ(occurrences(events, " run id="), 1u) << events;
    EXPECT_GE(jsonNumber(summary, "convergence_tick"), 171) << summary;
    EXPECT_FALSE(fs::exists(run / "logs" / "world.state"));
    EXPECT_TRUE(processesWith({"--domain 79"}).empty());
}

TEST(ProcessDeath, AnAgentStartedAgainWithItsIdTakesItsRobotBackFromItsLastBeacon) {
    const fs::path dir = scratch("agent-restart");
    std::string log;
    const pid_t pid = startAndRecord(dir, 80, 39, log);
    ASSERT_GT(pid, 0) << log;
    const fs::path run = dir / "run";
    const auto victims = processesWith({"swarm-agent", "--domain 80", "--id 5 "});
    ASSERT_EQ(victims.size(), 1u);
    std::string cmdline = readAll(fs::path("/proc") / std::to_string(victims[0]) / "cmdline");
    kill(victims[0], SIGKILL);
    ASSERT_TRUE(waitForLine(run / "events.log", std::regex("lost agent=5 "), 10s, log)) << log;

    // Started again by hand, with the arguments it had.
    std::vector<std::string> argv;
    for (std::size_t at = 0, end = 0; at < cmdline.size(); at = end + 1) {
        end = cmdline.find('\0', at);
        argv.push_back(cmdline.substr(at, end - at));
    }
    const std::string body = readAll(run / "logs" / "agent-5.body");
    std::istringstream fields(body.substr(body.find('\n') + 1));
    std::string key;
    std::string runId;
    long long tick = 0;
    double x = 0;
    double y = 0;
    fields >> key >> runId >> tick >> x >> y;
    ASSERT_TRUE(fields) << body;
    // Its arguments name a spare participant id, which it takes because its predecessor died with the first.
    const pid_t again = spawnProgram(argv, dir / "agent-5-again.log");
    // It takes its robot back once it has joined: well within the 13 s the whole test takes alone, but once
    // not within 30 s in a full suite on a slow hour of a 2-core machine, so the deadline leaves room.
    ASSERT_TRUE(waitForLine(dir / "agent-5-again.log",
                            std::regex("takes its robot back at \\(([0-9.]+), ([0-9.]+)\\)"), 60s, log))
        << log;
    EXPECT_NE(log.find("died as participant id 7; this one takes the spare id"), std::string::npos) << log;
    char expected[64];
    std::snprintf(expected, sizeof expected, "takes its robot back at (%.2f, %.2f)", x, y);
    EXPECT_NE(log.find(expected), std::string::npos) << log << "\nbody: " << body;
    ASSERT_TRUE(waitForLine(run / "events.log", std::regex("rejoin agent=5"), 30s, log)) << log;

    EXPECT_EQ(waitFor(pid, 90s), 0) << readAll(dir / "swarm.log");
    EXPECT_EQ(waitFor(again, 30s), 0) << readAll(dir / "agent-5-again.log");
    const std::string summary = readAll(run / "summary.json");
    EXPECT_EQ(jsonNumber(summary, "alive"), 12) << summary;
    EXPECT_FALSE(std::isnan(jsonNumber(summary, "convergence_tick"))) << summary;
    // Where the record first shows the robot back is a move or two from where it was lost.
    const auto back = swarm::record::readRunDirectory(run.string());
    ASSERT_TRUE(back) << back.error();
    std::optional<swarm::core::Vec2> whenLost;
    std::optional<swarm::core::Vec2> whenBack;
    bool seenLost = false;
    for (const auto& frame : back.value().frames) {
        for (const auto& r : frame.robots) {
            if (r.id != 5) {
                continue;
            }
            if (!r.alive && !seenLost) {
                seenLost = true;
            } else if (r.alive && seenLost && !whenBack) {
                whenBack = r.pos;
            } else if (r.alive && !seenLost) {
                whenLost = r.pos;
            }
        }
    }
    ASSERT_TRUE(whenLost && whenBack);
    EXPECT_LT((*whenBack - *whenLost).norm(), 2.0) << "not from a new start";
    EXPECT_FALSE(fs::exists(run / "logs" / "agent-5.body"));
    EXPECT_TRUE(processesWith({"--domain 80"}).empty());
}

TEST(ProcessDeath, StateFilesAProcessCannotReadAreReplacedNotObeyed) {
    const fs::path dir = scratch("stale-state");
    const fs::path logs = dir / "run" / "logs";
    fs::create_directories(logs);
    // What an older build, or a crash of another run, could have left where this run keeps its state.
    std::ofstream(logs / "agent-2.body") << "swarm-agent-body 1\nrun-old 20 43.7 35.2 0 0 24 3.8\n";
    std::ofstream(logs / "world.state") << "swarm-world-state 1\nrun_id r\nagents many\n";
    const pid_t pid = spawnSwarm({"run", "circle", "--agents", "6", "--domain", "83", "--max-ticks", "60",
                                  "--out", (dir / "run").string(), "--quiet", "--max-seconds", "90"},
                                 dir / "swarm.log");
    EXPECT_EQ(waitFor(pid, 90s), 0) << readAll(dir / "swarm.log");
    EXPECT_EQ(jsonNumber(readAll(dir / "run" / "summary.json"), "alive"), 6);
    EXPECT_NE(readAll(logs / "agent-2.log").find("the robot starts afresh"), std::string::npos)
        << readAll(logs / "agent-2.log");
    EXPECT_NE(readAll(logs / "world.log").find("a new run starts"), std::string::npos)
        << readAll(logs / "world.log");
    EXPECT_FALSE(fs::exists(logs / "agent-2.body")) << "replaced, then removed at the end";
    EXPECT_TRUE(processesWith({"--domain 83"}).empty());
}
