// Real processes over real Fast DDS: `swarm run`, and world/monitor/agents started by hand.
// Each test uses its own DDS domain; they run one at a time (RUN_SERIAL) because the /dev/shm and
// process checks look at the whole host.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "swarm/config/scenario.hpp"
#include "swarm/dds/mailbox.hpp"
#include "swarm/dds/node.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/launch/supervisor.hpp"
#include "swarm/netlab/netns_lab.hpp"
#include "swarm/record/run_record.hpp"
#include "swarm/sim/simulation.hpp"
#include "swarm_msgsPubSubTypes.h"
#include "test_processes.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;

using namespace swarm_test;

namespace {

/// World, monitor and agents started one by one (not through `swarm run`) on `domain`, with their logs in
/// `dir`; the destructor stops them and removes their shared memory.
class HandStartedRun {
  public:
    HandStartedRun(const fs::path& dir, int domain) : dir_(dir), domain_(domain), processes_(dir.string()) {}
    ~HandStartedRun() {
        processes_.stopAll(3000);
        processes_.removeSharedMemory(domain_);
    }

    void startWorld(int agents) { startWorldWith({"--agents", std::to_string(agents)}); }
    /// The world of `scenario` with `sizing`: --agents N, or --join-settle S (as many agents as join).
    void startWorldWith(const std::vector<std::string>& sizing,
                        const std::string& scenario = kSource + "/scenarios/circle.textproto") {
        start("world", join(join({kBin + "/swarm-world", scenario}, sizing), netArgs(domain_)),
              (dir_ / "world.log").string());
    }
    void startMonitor() {
        monitor_ = start("monitor",
                         join({kBin + "/swarm-monitor", "--out", (dir_ / "run").string()}, netArgs(domain_)),
                         (dir_ / "monitor.log").string());
    }
    /// Agent number k; with `withId` it is started with --id k, else it asks the world for an id.
    int startAgent(int k, bool withId = true) {
        std::vector<std::string> argv = {kBin + "/swarm-agent"};
        if (withId) {
            argv.insert(argv.end(), {"--id", std::to_string(k)});
        }
        return start("agent", join(argv, netArgs(domain_)),
                     (dir_ / ("agent" + std::to_string(k) + ".log")).string());
    }
    /// The world for `agents`, the monitor and agents 0 .. agents-1 with their ids, their indices in
    /// processes(); returns once the run has ticked for `secondsInto` (false, with the world's log in
    /// `log`, when tick 0 did not come within 40 s).
    bool startTicking(int agents, double secondsInto, std::vector<int>& indices, std::string& log) {
        startWorld(agents);
        startMonitor();
        for (int i = 0; i < agents; ++i) {
            indices.push_back(startAgent(i));
        }
        const auto start = waitForLine(dir_ / "world.log", std::regex("tick 0 in ([0-9.]+) s"), 40s, log);
        if (!start) {
            return false;
        }
        std::this_thread::sleep_for(std::chrono::duration<double>(std::stod((*start)[1]) + secondsInto));
        return true;
    }
    /// Waits for the monitor to end the run; true if it did within `limit`.
    bool waitForMonitor(std::chrono::seconds limit) {
        const auto until = std::chrono::steady_clock::now() + limit;
        while (monitorRunning() && std::chrono::steady_clock::now() < until) {
            processes_.reap();
            processes_.scanSharedMemory();
            std::this_thread::sleep_for(100ms);
        }
        return !monitorRunning();
    }
    int monitorStatus() const { return processes_.children()[monitor_].status; }
    swarm::launch::Supervisor& processes() { return processes_; }

  private:
    /// A fork that failed ends the test binary, saying so (Result::value of a failure).
    int start(const std::string& name, const std::vector<std::string>& argv, const std::string& log) {
        return processes_.start(name, argv, log).value();
    }

    bool monitorRunning() const { return processes_.children()[monitor_].running; }

    fs::path dir_;
    int domain_;
    swarm::launch::Supervisor processes_;
    int monitor_ = -1;
};

/// What `swarm sim` gives for a scenario with 12 agents and 300 ticks over seeds 1..seeds.
struct SimulatedRange {
    double coverageMin = 1.0;
    double coverageMax = 0.0;
    double distanceMin = std::numeric_limits<double>::infinity();
};

SimulatedRange simulatedOverSeeds(const std::string& scenario, const std::string& controller, int seeds) {
    SimulatedRange range;
    for (int seed = 1; seed <= seeds; ++seed) {
        swarm::config::Overrides same;
        same.agents = 12;
        same.maxTicks = 300;
        same.controller = controller;
        same.seed = static_cast<std::uint64_t>(seed);
        const auto spec =
            swarm::config::loadScenario(kSource + "/scenarios/" + scenario + ".textproto", same);
        EXPECT_TRUE(spec) << spec.error();
        if (!spec) {
            return range;
        }
        const auto simulated = swarm::sim::runScenario(spec.value(), {});
        range.coverageMin = std::min(range.coverageMin, simulated.summary.final.coverageRate);
        range.coverageMax = std::max(range.coverageMax, simulated.summary.final.coverageRate);
        range.distanceMin = std::min(range.distanceMin, simulated.summary.totalDistance);
    }
    return range;
}

}  // namespace

TEST(SwarmRun, TwentyAgentProcessesCoverTheCircleAndConverge) {
    const fs::path dir = scratch("twenty");
    const auto shmBefore = sharedMemoryFiles();
    const pid_t pid = spawnSwarm({"run", "circle", "--agents", "20", "--domain", "61", "--out",
                                  (dir / "run").string(), "--quiet", "--max-seconds", "120"},
                                 dir / "swarm.log");
    ASSERT_EQ(waitFor(pid, 150s), 0) << readAll(dir / "swarm.log");
    const std::string summary = readAll(dir / "run" / "summary.json");
    // The simulator gives 58.2 % for this scenario (seed 1); the distributed run must be close.
    EXPECT_GE(jsonNumber(summary, "coverage_rate"), 0.52) << summary;
    EXPECT_FALSE(std::isnan(jsonNumber(summary, "convergence_tick"))) << summary;
    EXPECT_EQ(jsonNumber(summary, "alive"), 20);
    EXPECT_NE(summary.find("\"mode\": \"distributed\""), std::string::npos);
    EXPECT_TRUE(fs::exists(dir / "run" / "metrics.csv"));
    EXPECT_NE(readAll(dir / "run" / "events.log").find("all_joined agents=20"), std::string::npos);
    // Every robot on this host, which hears itself: one node, one pair of nodes.
    char host[256] = {};
    gethostname(host, sizeof host - 1);
    std::string ids;
    for (int id = 0; id < 20; ++id) {
        ids += (id > 0 ? ", " : "") + std::to_string(id);
    }
    EXPECT_NE(summary.find("\"nodes\": {\"" + std::string(host) + "\": [" + ids + "]}"), std::string::npos)
        << summary;
    EXPECT_NE(summary.find("{\"from\": \"" + std::string(host) + "\", \"to\": \"" + std::string(host) + "\""),
              std::string::npos)
        << summary;
    EXPECT_TRUE(processesWith({"--domain 61"}).empty());
    EXPECT_EQ(sharedMemoryFiles(), shmBefore);
}

TEST(SwarmRun, MonitorStartedLateStillGetsTheMapAndEveryAgent) {
    const fs::path dir = scratch("late");
    const auto shmBefore = sharedMemoryFiles();
    {
        HandStartedRun run(dir, 62);
        run.startWorld(10);
        for (int i = 0; i < 10; ++i) {
            run.startAgent(i);
        }
        std::string worldLog;
        ASSERT_TRUE(waitForLine(dir / "world.log", std::regex("tick 0 in"), 30s, worldLog)) << worldLog;
        std::this_thread::sleep_for(3s);  // the run is under way: tick ~20
        run.startMonitor();
        ASSERT_TRUE(run.waitForMonitor(90s)) << readAll(dir / "monitor.log");
        EXPECT_EQ(run.monitorStatus(), 0);
    }
    const std::string summary = readAll(dir / "run" / "summary.json");
    EXPECT_EQ(jsonNumber(summary, "area_cells"), 6376) << summary;  // the whole circle arrived
    EXPECT_EQ(jsonNumber(summary, "alive"), 10) << summary;
    const std::string events = readAll(dir / "run" / "events.log");
    EXPECT_NE(events.find("all_joined agents=10"), std::string::npos) << events;
    EXPECT_NE(events.find("late=1"), std::string::npos)
        << "the monitor should see the agents as already running";
    EXPECT_EQ(sharedMemoryFiles(), shmBefore);
}

TEST(SwarmRun, WorldWithJoinSettleRunsWithAsManyAgentsAsJoined) {
    // As `docker-compose up --scale agent=N` starts them: nobody tells the world N, agents arrive one by one.
    const fs::path dir = scratch("settle");
    {
        HandStartedRun run(dir, 72);
        run.startWorldWith({"--join-settle", "2"});
        run.startMonitor();
        for (int k = 0; k < 8; ++k) {
            run.startAgent(k, false);
            std::this_thread::sleep_for(300ms);
        }
        std::string log;
        ASSERT_TRUE(waitForLine(dir / "world.log", std::regex("8 of 8 agents joined; tick 0 in"), 30s, log))
            << log;
        ASSERT_TRUE(run.waitForMonitor(90s)) << readAll(dir / "monitor.log");
        EXPECT_EQ(run.monitorStatus(), 0);
    }
    const std::string summary = readAll(dir / "run" / "summary.json");
    EXPECT_EQ(jsonNumber(summary, "agents"), 8) << summary;
    EXPECT_EQ(jsonNumber(summary, "alive"), 8) << summary;
    EXPECT_FALSE(std::isnan(jsonNumber(summary, "convergence_tick"))) << summary;
    EXPECT_NE(readAll(dir / "run" / "events.log").find("all_joined agents=8"), std::string::npos);
}

TEST(SwarmRun, AWorldWhoseSwarmDoesNotAssembleGivesUpAtTheJoinTimeoutAndNamesWhoIsMissing) {
    const fs::path dir = scratch("not-assembled");
    HandStartedRun run(dir, 73);
    run.startWorldWith({"--agents", "3", "--join-timeout", "4"});
    run.startMonitor();
    run.startAgent(0);
    run.startAgent(1);  // agent 2 never comes
    const auto started = std::chrono::steady_clock::now();
    std::string log;
    ASSERT_TRUE(waitForLine(
        dir / "world.log",
        std::regex("only 2 of 3 agents joined within the join timeout of 4 s; not joined: 2"), 30s, log))
        << log;
    ASSERT_TRUE(run.waitForMonitor(15s)) << readAll(dir / "monitor.log");
    EXPECT_LT(std::chrono::steady_clock::now() - started, 20s);
    const auto& children = run.processes().children();
    while (children[0].running && std::chrono::steady_clock::now() - started < 30s) {
        run.processes().reap();
        std::this_thread::sleep_for(50ms);
    }
    EXPECT_EQ(children[0].status, 1) << "the world's exit status";
    EXPECT_EQ(run.monitorStatus(), 3) << "the monitor writes no run directory for a run that never started";
    EXPECT_FALSE(fs::exists(dir / "run" / "summary.json"));
}

/// A participant that asks to join as robot `id` and is never heard: no beacon, no report of its own.
class SilentJoiner {
  public:
    SilentJoiner(int domain, std::uint32_t id) {
        swarm::dds::NetworkOptions network;
        network.domain = domain;
        network.qosFile = kSource + "/common/dds/swarm_qos.xml";
        auto created = swarm::dds::Node::create(network, "silent");
        EXPECT_TRUE(created) << created.error();
        node_ = std::move(created).value();
        auto made = node_->writerOn<swarm::msg::JoinRequestPubSubType>(
            node_->publisher(), swarm::dds::kJoinRequestTopic, swarm::dds::kStateWriterProfile);
        EXPECT_TRUE(made) << made.error();
        swarm::msg::JoinRequest request;
        request.token("silent");
        request.requested_id(static_cast<std::int32_t>(id));
        request.start_neighbours(-1);
        made.value()->write(&request);
    }

  private:
    std::unique_ptr<swarm::dds::Node> node_;
};

TEST(SwarmRun, ARunWhoseRobotsCannotHearTheirStartNeighboursDoesNotStart) {
    // Three robots starting within 4 cells of each other (d_max 20); robot 2 joins but is never heard.
    // Before the world waited for its robots to hear each other, this run started, and robots 0 and 1
    // decided their first ticks without a neighbour they should have felt (a secured run's handshakes
    // came late: CI of 2026-12-22, converged at tick 39 having moved 25 cells instead of 59).
    const fs::path dir = scratch("deaf-start");
    const fs::path scenario = dir / "close.textproto";
    std::ofstream(scenario) << "name: \"close\"\nmap: \"" << kSource
                            << "/maps/circle.pgm\"\nagents: 3\nplacement { kind: CONCENTRATED radius: 4 }\n";
    HandStartedRun run(dir, 89);
    run.startWorldWith({"--agents", "3", "--join-timeout", "6"}, scenario.string());
    run.startAgent(0);
    run.startAgent(1);
    const SilentJoiner silent(89, 2);
    std::string log;
    ASSERT_TRUE(
        waitForLine(dir / "world.log",
                    std::regex("all 3 agents joined, but within the join timeout of 6 s these robots did "
                               "not hear every robot that starts within their d_max .*: 0 \\(hears 1 of "
                               "2\\), 1 \\(hears 1 of 2\\), 2 \\(start not known yet\\)"),
                    30s, log))
        << log;
    const auto& children = run.processes().children();
    const auto started = std::chrono::steady_clock::now();
    while (children[0].running && std::chrono::steady_clock::now() - started < 10s) {
        run.processes().reap();
        std::this_thread::sleep_for(50ms);
    }
    EXPECT_EQ(children[0].status, 1) << "the world's exit status";
    EXPECT_EQ(readAll(dir / "world.log").find("tick 0 in"), std::string::npos) << readAll(dir / "world.log");
}

TEST(SwarmRun, AWorldThatAwaitsTheMonitorStartsOnlyOnceTheMonitorHearsEveryRobot) {
    // Before tick 0 waited for the monitor, a secured run could start with a robot the monitor had not
    // matched; its agent joined again mid-run, and the run converged in the gap with that robot counted
    // lost (CI, 2026-12-23: 11 of 12 alive, exit 0). Here the monitor comes 3 s after the robots are ready.
    const fs::path dir = scratch("await-monitor");
    HandStartedRun run(dir, 101);
    run.startWorldWith({"--agents", "3", "--await-monitor", "--max-ticks", "60"});
    for (int i = 0; i < 3; ++i) {
        run.startAgent(i);
    }
    std::string log;
    ASSERT_TRUE(waitForLine(dir / "world.log",
                            std::regex("all 3 agents joined; tick 0 once .* and the monitor hears it"), 30s,
                            log))
        << log;
    std::this_thread::sleep_for(3s);
    EXPECT_EQ(readAll(dir / "world.log").find("tick 0 in"), std::string::npos)
        << "started without the monitor\n"
        << readAll(dir / "world.log");
    run.startMonitor();
    ASSERT_TRUE(waitForLine(dir / "world.log", std::regex("tick 0 in"), 30s, log)) << log;
    ASSERT_TRUE(run.waitForMonitor(60s)) << readAll(dir / "monitor.log");
    EXPECT_EQ(run.monitorStatus(), 0) << readAll(dir / "monitor.log");
    const std::string events = readAll(dir / "run" / "events.log");
    EXPECT_NE(events.find("tick=0 all_joined agents=3"), std::string::npos)
        << "the monitor heard every robot before tick 0\n"
        << events;
}

TEST(SwarmRun, ARunWhoseSwarmCannotAssembleEndsAtTheJoinTimeoutAndLeavesNothingBehind) {
    const fs::path dir = scratch("cannot-assemble");
    const auto shmBefore = sharedMemoryFiles();
    const auto started = std::chrono::steady_clock::now();
    const pid_t pid = spawnSwarm({"run", "circle", "--agents", "4", "--domain", "74", "--join-timeout", "5",
                                  "--out", (dir / "run").string(), "--quiet", "--max-seconds", "300"},
                                 dir / "swarm.log");
    // Agent 3 is frozen the moment it appears, before it can ask to join: the swarm cannot assemble.
    std::vector<pid_t> frozen;
    while (frozen.empty() && std::chrono::steady_clock::now() - started < 20s) {
        frozen = processesWith({"swarm-agent", "--domain 74", "--id 3"});
    }
    ASSERT_EQ(frozen.size(), 1u) << readAll(dir / "swarm.log");
    kill(frozen[0], SIGSTOP);
    EXPECT_EQ(waitFor(pid, 60s), 1) << readAll(dir / "swarm.log");
    EXPECT_LT(std::chrono::steady_clock::now() - started, 25s) << "not the --max-seconds of 300";
    const std::string out = readAll(dir / "swarm.log");
    EXPECT_NE(out.find("only 3 of 4 agents joined within the join timeout of 5 s; not joined: 3"),
              std::string::npos)
        << out;
    EXPECT_TRUE(processesWith({"--domain 74"}).empty());
    EXPECT_EQ(sharedMemoryFiles(), shmBefore);
    EXPECT_FALSE(fs::exists(fs::temp_directory_path() / "swarm-dvf-domains" / "74.lock"))
        << "the domain's lock file is removed with the run";
}

TEST(SwarmRun, KilledAgentsAreReportedWithinTwoSecondsAndTheRunGoesOn) {
    const fs::path dir = scratch("kill");
    const auto shmBefore = sharedMemoryFiles();
    {
        HandStartedRun run(dir, 63);
        std::vector<int> agents;
        std::string log;
        ASSERT_TRUE(run.startTicking(12, 2.0, agents, log)) << log;  // kill at about tick 20
        run.processes().scanSharedMemory();  // what the victims mapped, to clean up after them
        const long long killedAt = wallNs();
        run.processes().signal(agents[3], SIGKILL);
        run.processes().signal(agents[7], SIGKILL);
        for (const int victim : {3, 7}) {
            const auto m = waitForLine(
                dir / "monitor.log",
                std::regex("wall_ns=([0-9]+) [^\\n]* lost agent=" + std::to_string(victim) + " "), 10s, log);
            ASSERT_TRUE(m.has_value()) << log;
            const double delaySeconds = static_cast<double>(std::stoll((*m)[1]) - killedAt) / 1e9;
            std::printf("agent %d reported lost %.2f s after its SIGKILL\n", victim, delaySeconds);
            EXPECT_LT(delaySeconds, 2.0) << "agent " << victim;
        }
        // The survivors go on to converge and the monitor ends the run with 10 alive.
        ASSERT_TRUE(run.waitForMonitor(90s)) << readAll(dir / "monitor.log");
    }
    const std::string summary = readAll(dir / "run" / "summary.json");
    EXPECT_EQ(jsonNumber(summary, "alive"), 10) << summary;
    EXPECT_FALSE(std::isnan(jsonNumber(summary, "convergence_tick"))) << summary;
    EXPECT_EQ(sharedMemoryFiles(), shmBefore);
}

TEST(SwarmRun, AnAgentHeldBackSkipsTicksAndTheMonitorSaysSoAtTheEnd) {
    const fs::path dir = scratch("held-back");
    {
        HandStartedRun run(dir, 75);
        std::vector<int> agents;
        std::string log;
        ASSERT_TRUE(run.startTicking(12, 2.0, agents, log)) << log;
        // Six periods without the CPU, as a host that cannot keep up gives them; under the 1 s deadline.
        run.processes().signal(agents[5], SIGSTOP);
        std::this_thread::sleep_for(600ms);
        run.processes().signal(agents[5], SIGCONT);
        ASSERT_TRUE(run.waitForMonitor(90s)) << readAll(dir / "monitor.log");
    }
    const std::string summary = readAll(dir / "run" / "summary.json");
    EXPECT_GE(jsonNumber(summary, "loop_overruns"), 4) << summary;
    EXPECT_NE(readAll(dir / "monitor.log").find("agents fell behind their 100 ms period and skipped"),
              std::string::npos)
        << readAll(dir / "monitor.log");
}

TEST(SwarmRun, AMonitorStartedAfterTheScenarioFailedRobotsReportsThemAndJudgesTheRun) {
    const fs::path dir = scratch("late-monitor");
    std::ofstream(dir / "early.textproto")
        << "name: \"early\"\nmap: \"" << kSource << "/maps/circle.pgm\"\nagents: 6\nseed: 2\nmax_ticks: 400\n"
        << "failure { tick: 5 count: 2 }\n";
    {
        HandStartedRun run(dir, 85);
        run.startWorldWith({"--agents", "6"}, (dir / "early.textproto").string());
        for (int i = 0; i < 6; ++i) {
            run.startAgent(i);
        }
        std::string log;
        const auto start = waitForLine(dir / "world.log", std::regex("tick 0 in ([0-9.]+) s"), 40s, log);
        ASSERT_TRUE(start.has_value()) << log;
        // Two seconds past the failures of tick 5: the two robots fell silent before the monitor was there.
        std::this_thread::sleep_for(std::chrono::duration<double>(std::stod((*start)[1]) + 2.0));
        run.startMonitor();
        ASSERT_TRUE(run.waitForMonitor(90s)) << readAll(dir / "monitor.log");
        EXPECT_EQ(run.monitorStatus(), 0) << readAll(dir / "monitor.log");
    }
    const std::string summary = readAll(dir / "run" / "summary.json");
    const std::string events = readAll(dir / "run" / "events.log");
    EXPECT_EQ(occurrences(events, "reason=failed_by_scenario"), 2u) << events;
    EXPECT_NE(events.find("all_joined agents=6"), std::string::npos) << events;
    EXPECT_NE(events.find("end converged"), std::string::npos) << "not waiting for the two it never heard\n"
                                                               << events;
    EXPECT_EQ(jsonNumber(summary, "alive"), 4) << summary;
}

TEST(SwarmRun, CtrlCLeavesNoProcessAndNoSharedMemoryBehind) {
    const fs::path dir = scratch("ctrlc");
    const auto shmBefore = sharedMemoryFiles();
    const pid_t pid = spawnSwarm({"run", "circle", "--agents", "10", "--domain", "64", "--out",
                                  (dir / "run").string(), "--max-seconds", "120"},
                                 dir / "swarm.log");
    std::string log;
    // The run is ticking once the world's start delay (a second or two) has passed.
    ASSERT_TRUE(waitForLine(dir / "run" / "logs" / "world.log", std::regex("tick 0 in"), 40s, log)) << log;
    std::this_thread::sleep_for(3s);
    ASSERT_FALSE(processesWith({"swarm-agent", "--domain 64"}).empty());
    kill(pid, SIGINT);
    EXPECT_NE(waitFor(pid, 20s), -1);
    EXPECT_TRUE(processesWith({"--domain 64"}).empty());
    EXPECT_EQ(sharedMemoryFiles(), shmBefore);
    EXPECT_TRUE(fs::exists(dir / "run" / "summary.json")) << "the monitor writes what it has on a stop";
}

TEST(SwarmRun, AKilledChildLeavesNoSharedMemoryBehind) {
    const fs::path dir = scratch("killed-child");
    const auto shmBefore = sharedMemoryFiles();
    const pid_t pid = spawnSwarm({"run", "circle", "--agents", "6", "--domain", "65", "--out",
                                  (dir / "run").string(), "--max-seconds", "120"},
                                 dir / "swarm.log");
    std::string log;
    // The run is ticking once the world's start delay (a second or two) has passed.
    ASSERT_TRUE(waitForLine(dir / "run" / "logs" / "world.log", std::regex("tick 0 in"), 40s, log)) << log;
    std::this_thread::sleep_for(3s);
    const auto victims = processesWith({"swarm-agent", "--domain 65", "--id 2"});
    ASSERT_EQ(victims.size(), 1u);
    kill(victims[0], SIGKILL);
    EXPECT_EQ(waitFor(pid, 90s), 0) << readAll(dir / "swarm.log");
    EXPECT_TRUE(processesWith({"--domain 65"}).empty());
    EXPECT_EQ(sharedMemoryFiles(), shmBefore);
    EXPECT_EQ(jsonNumber(readAll(dir / "run" / "summary.json"), "alive"), 5);
}

TEST(SwarmRun, AgentsStartedWithoutAnIdAreGivenDistinctIdsByTheWorld) {
    const fs::path dir = scratch("no-id");
    const auto shmBefore = sharedMemoryFiles();
    {
        HandStartedRun run(dir, 66);
        run.startWorld(4);
        run.startMonitor();
        for (int i = 0; i < 4; ++i) {
            run.startAgent(i, false);
        }
        ASSERT_TRUE(run.waitForMonitor(90s)) << readAll(dir / "monitor.log");
    }
    const std::string positions = readAll(dir / "run" / "final_positions.csv");
    for (const char* row : {"\n0,", "\n1,", "\n2,", "\n3,"}) {
        EXPECT_NE(positions.find(row), std::string::npos) << positions;
    }
    EXPECT_EQ(sharedMemoryFiles(), shmBefore);
}

TEST(SwarmRun, TheWorldRunsTheAreaAndFailureScheduleExactlyAsTheSimulator) {
    const fs::path dir = scratch("schedule");
    std::ofstream(dir / "schedule.textproto")
        << "name: \"schedule\"\nmap: \"" << kSource
        << "/maps/star.pgm\"\nagents: 12\nseed: 4\nmax_ticks: 400\n"
        << "dynamics { events: 2 first_tick: 20 every_ticks: 20 grow_probability: 0.5 }\n"
        << "failure { tick: 30 count: 2 }\n";
    const auto spec = swarm::config::loadScenario((dir / "schedule.textproto").string());
    ASSERT_TRUE(spec) << spec.error();
    const auto simulated = swarm::sim::runScenario(spec.value(), {});

    const pid_t pid = spawnSwarm({"run", (dir / "schedule.textproto").string(), "--domain", "67", "--out",
                                  (dir / "run").string(), "--quiet", "--max-seconds", "120"},
                                 dir / "swarm.log");
    ASSERT_EQ(waitFor(pid, 150s), 0) << readAll(dir / "swarm.log");
    const std::string summary = readAll(dir / "run" / "summary.json");
    const std::string events = readAll(dir / "run" / "events.log");
    // Same seed, same random stream: the area grows into exactly the same cells.
    EXPECT_EQ(jsonNumber(summary, "area_cells"), simulated.summary.final.areaCells) << summary;
    EXPECT_NE(events.find("map version=2"), std::string::npos) << events;
    EXPECT_EQ(jsonNumber(summary, "alive"), 10) << summary;
    EXPECT_EQ(occurrences(events, "reason=failed_by_scenario"), 2u) << events;
    EXPECT_GE(jsonNumber(summary, "convergence_tick"), 41) << "convergence counts only after the last change";
}

TEST(SwarmRun, ConfiguredBeaconLossAndLatencyAreWhatTheAgentsMeasure) {
    const fs::path dir = scratch("loss");
    const pid_t pid =
        spawnSwarm({"run", "circle", "--agents", "12", "--loss", "20%", "--latency", "100ms", "--domain",
                    "68", "--out", (dir / "run").string(), "--quiet", "--max-seconds", "120"},
                   dir / "swarm.log");
    ASSERT_EQ(waitFor(pid, 150s), 0) << readAll(dir / "swarm.log");
    const std::string summary = readAll(dir / "run" / "summary.json");
    // About 4000 beacons are heard or lost: the standard error of the measured rate is under 1 point.
    EXPECT_NEAR(jsonNumber(summary, "agent_loss_rate"), 0.20, 0.03) << summary;
    // One tick (100 ms) of beacon period plus the configured 100 ms, tick-quantized (measured ~220 ms);
    // without the latency it is ~105 ms.
    const double age = jsonNumber(summary, "agent_beacon_age_mean_ms");
    EXPECT_GT(age, 170.0) << summary;
    EXPECT_LT(age, 330.0) << summary;
    EXPECT_NE(summary.find("\"link_configured\": {\"loss\": 0.2,"), std::string::npos) << summary;
    EXPECT_FALSE(std::isnan(jsonNumber(summary, "convergence_tick"))) << summary;
}

TEST(SwarmRun, AgentsHearEachOtherThroughTheirMailboxesAndAKilledAgentsMailboxGoesWithTheRun) {
    const fs::path dir = scratch("mailboxes");
    const auto shmBefore = sharedMemoryFiles();
    constexpr int kDomain = 97;
    const pid_t pid =
        spawnSwarm({"run", "circle", "--agents", "12", "--mailboxes", "--domain", std::to_string(kDomain),
                    "--out", (dir / "run").string(), "--quiet", "--max-seconds", "120"},
                   dir / "swarm.log");
    // The run's mailboxes: those named after a port of its domain (7400 + 250 * domain + offset).
    const auto mailboxesOfTheRun = [] {
        std::vector<swarm::dds::MailboxCounts> mine;
        for (const auto& m : swarm::dds::mailboxesOnThisHost()) {
            const int port = std::stoi(m.name.substr(m.name.rfind('-') + 1));
            if (port >= 7400 + 250 * kDomain && port < 7400 + 250 * (kDomain + 1)) {
                mine.push_back(m);
            }
        }
        return mine;
    };
    // Every agent has one, and its neighbours' beacons go into it.
    std::vector<swarm::dds::MailboxCounts> seen;
    const auto until = std::chrono::steady_clock::now() + 60s;
    const auto allCarry = [&] {
        return seen.size() == 12 &&
               std::all_of(seen.begin(), seen.end(), [](const auto& m) { return m.posted > 100; });
    };
    while (!allCarry() && std::chrono::steady_clock::now() < until) {
        std::this_thread::sleep_for(200ms);
        seen = mailboxesOfTheRun();
    }
    ASSERT_TRUE(allCarry()) << seen.size() << " mailboxes; " << readAll(dir / "swarm.log");
    const auto victim = processesWith({"swarm-agent", "--domain " + std::to_string(kDomain), "--id 4 "});
    ASSERT_EQ(victim.size(), 1u);
    kill(victim[0], SIGKILL);  // it leaves its mailbox behind, as it leaves Fast DDS's port files

    EXPECT_EQ(waitFor(pid, 150s), 0) << readAll(dir / "swarm.log");
    const std::string summary = readAll(dir / "run" / "summary.json");
    EXPECT_NE(summary.find("\"mailboxes\": true"), std::string::npos) << summary;
    EXPECT_NE(readAll(dir / "swarm.log").find("udp with mailboxes"), std::string::npos);
    EXPECT_EQ(jsonNumber(summary, "alive"), 11) << summary;
    EXPECT_FALSE(std::isnan(jsonNumber(summary, "convergence_tick"))) << summary;
    EXPECT_GE(jsonNumber(summary, "in_range_delivery"), 0.99) << summary;
    EXPECT_EQ(jsonNumber(summary, "beacons_lost_by_agents"), 0) << "no mailbox was full: " << summary;
    EXPECT_NE(readAll(dir / "run" / "events.log").find("lost agent=4 "), std::string::npos);
    EXPECT_TRUE(mailboxesOfTheRun().empty());
    EXPECT_EQ(sharedMemoryFiles(), shmBefore);
    EXPECT_TRUE(processesWith({"--domain " + std::to_string(kDomain)}).empty());
}

TEST(SwarmRun, APartitionCutsTheAgentsAsInTheSimulatorAndTheMonitorRecordsItAndTheHeal) {
    const fs::path dir = scratch("partition");
    const std::string scenario =
        "name: \"cut\"\nmap: \"" + kSource +
        "/maps/circle.pgm\"\nagents: 12\nseed: 2\nplacement { kind: CONCENTRATED radius: 5 }\n";
    std::ofstream(dir / "uncut.textproto") << scenario;
    std::ofstream(dir / "cut.textproto")
        << scenario << "partition { start_tick: 10 end_tick: 100 agent_id: [0, 1, 2, 3, 4, 5] }\n";
    const auto cutSpec = swarm::config::loadScenario((dir / "cut.textproto").string());
    const auto uncutSpec = swarm::config::loadScenario((dir / "uncut.textproto").string());
    ASSERT_TRUE(cutSpec && uncutSpec);
    const auto cutSim = swarm::sim::runScenario(cutSpec.value(), {.recordSeries = true});
    const auto uncutSim = swarm::sim::runScenario(uncutSpec.value(), {.recordSeries = true});
    const double simAtHeal = cutSim.summary.partitions.at(0).coverageAtHeal;
    const double uncutAtHeal = uncutSim.series.at(100).placement.coverageRate;
    ASSERT_LT(simAtHeal, uncutAtHeal - 0.05) << "the scenario must show the cut (sim: 20.5 % against 27.8 %)";

    const pid_t pid = spawnSwarm({"run", (dir / "cut.textproto").string(), "--domain", "70", "--out",
                                  (dir / "run").string(), "--quiet", "--max-seconds", "120"},
                                 dir / "swarm.log");
    ASSERT_EQ(waitFor(pid, 150s), 0) << readAll(dir / "swarm.log");
    const std::string summary = readAll(dir / "run" / "summary.json");
    const std::string events = readAll(dir / "run" / "events.log");
    EXPECT_NE(events.find("tick=10 partition cut agents=6 until_tick=100"), std::string::npos) << events;
    EXPECT_NE(events.find("tick=100 partition healed agents=6"), std::string::npos) << events;
    // The agents cut the same links as the simulator: the coverage at the heal is near the simulator's
    // (timing makes the trajectories drift: 0.9 and 3.9 points seen here) and clearly below the uncut
    // swarm's; afterwards it recovers.
    EXPECT_NEAR(jsonNumber(summary, "coverage_at_heal"), simAtHeal, 0.05) << summary;
    EXPECT_LT(jsonNumber(summary, "coverage_at_heal"), uncutAtHeal - 0.02) << summary;
    EXPECT_GT(jsonNumber(summary, "coverage_final"), jsonNumber(summary, "coverage_at_heal") + 0.1)
        << summary;
    EXPECT_GT(jsonNumber(summary, "recovered_tick"), 100) << summary;
    EXPECT_GT(jsonNumber(summary, "convergence_tick"), 100) << summary;
}

/// Network namespaces whose name holds `part` (`ip netns` keeps them in /run/netns).
std::vector<std::string> namespacesWith(const std::string& part) {
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator("/run/netns", ec)) {
        if (entry.path().filename().string().find(part) != std::string::npos) {
            names.push_back(entry.path().filename().string());
        }
    }
    return names;
}

TEST(SwarmRunNetns, KernelLossBetweenAgentHostsIsWhatTheAgentsMeasureAndTheSwarmConverges) {
    if (const std::string why = swarm::netlab::NetnsLab::unavailableReason(); !why.empty()) {
        GTEST_SKIP() << "swarm run --netns " << why;
    }
    const fs::path dir = scratch("netns");
    // A lab left by a run that was SIGKILLed (its pid is gone) must be removed by the next run.
    const pid_t gone = fork();
    if (gone == 0) {
        _exit(0);
    }
    waitpid(gone, nullptr, 0);
    const std::string stale = "swarm-" + std::to_string(gone) + "-agent-0";
    ASSERT_EQ(std::system(("ip netns add " + stale).c_str()), 0);

    const pid_t pid = spawnSwarm(
        {"run", "circle", "--agents", "20", "--netns", "--kernel-loss", "20%", "--kernel-delay", "100ms",
         "--domain", "69", "--out", (dir / "run").string(), "--quiet", "--max-seconds", "120"},
        dir / "swarm.log");
    const int status = waitFor(pid, 150s);
    const std::vector<std::string> left = namespacesWith("swarm-" + std::to_string(pid) + "-");
    ASSERT_EQ(status, 0) << readAll(dir / "swarm.log");
    const std::string summary = readAll(dir / "run" / "summary.json");
    // About 10 000 beacons are heard or lost between agent hosts: the standard error is under 0.5 point.
    EXPECT_NEAR(jsonNumber(summary, "agent_loss_rate"), 0.20, 0.03) << summary;
    // Held 100 ms in the kernel, then used at the next tick: ~165 ms against ~100 ms without the delay.
    EXPECT_GT(jsonNumber(summary, "agent_beacon_age_mean_ms"), 140.0) << summary;
    EXPECT_NE(summary.find("\"kernel_configured\": {\"loss\": 0.2, \"delay_ms\": 100,"), std::string::npos)
        << summary;
    EXPECT_FALSE(std::isnan(jsonNumber(summary, "convergence_tick"))) << summary;
    EXPECT_EQ(jsonNumber(summary, "alive"), 20) << summary;
    EXPECT_GE(jsonNumber(summary, "coverage_rate"), 0.52) << summary;
    EXPECT_TRUE(left.empty()) << "namespaces left: " << left.front();
    EXPECT_TRUE(namespacesWith(stale).empty()) << "the stale lab was not removed";
    EXPECT_TRUE(processesWith({"--domain 69"}).empty());
}

/// What `chromium --headless` prints for `args` (empty when it is not there or fails).
std::string chromium(const std::vector<std::string>& args) {
    std::string command =
        "timeout 90 chromium --headless --no-sandbox --disable-gpu --disable-background-networking "
        "--no-first-run --user-data-dir=$(mktemp -d)";
    for (const std::string& a : args) {
        command += " " + a;
    }
    command += " 2>/dev/null";
    std::string out;
    if (FILE* pipe = popen(command.c_str(), "r")) {
        char buffer[4096];
        std::size_t n = 0;
        while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) {
            out.append(buffer, n);
        }
        pclose(pipe);
    }
    return out;
}

/// The text of <span id="ID" ...> in a dumped page.
std::string spanText(const std::string& dom, const std::string& id) {
    const std::regex pattern("<span id=\"" + id + "\"[^>]*>([^<]*)<");
    std::smatch m;
    return std::regex_search(dom, m, pattern) ? m[1].str() : "";
}

TEST(SwarmRunDashboard, TheBrowserShowsTwentyAgentsAndTheirCoverageChanging) {
    if (std::system("command -v chromium >/dev/null 2>&1") != 0) {
        GTEST_SKIP() << "chromium is not installed (Debian: chromium; scripts/setup.sh installs it)";
    }
    const fs::path dir = scratch("dashboard");
    const std::string port = "18611";
    const pid_t pid = spawnSwarm({"run", "circle", "--agents", "20", "--web", port, "--domain", "71", "--out",
                                  (dir / "run").string(), "--quiet", "--max-seconds", "120"},
                                 dir / "swarm.log");
    std::string log;
    ASSERT_TRUE(waitForLine(dir / "swarm.log", std::regex("dashboard at http://127.0.0.1:" + port), 60s, log))
        << log;
    const std::string url = "http://127.0.0.1:" + port + "/";
    // The page polls every 100 ms; a virtual-time budget lets it run its timers before the dump.
    std::string first;
    const auto until = std::chrono::steady_clock::now() + 30s;
    while (spanText(first, "agents") != "20" && std::chrono::steady_clock::now() < until) {
        first = chromium({"--virtual-time-budget=3000", "--dump-dom", url});
    }
    EXPECT_EQ(spanText(first, "agents"), "20") << first.substr(0, 2000);
    std::this_thread::sleep_for(2s);
    const std::string second = chromium({"--virtual-time-budget=3000", "--dump-dom", url});
    EXPECT_EQ(spanText(second, "agents"), "20");
    EXPECT_FALSE(spanText(first, "coverage").empty());
    EXPECT_NE(spanText(first, "coverage"), spanText(second, "coverage"))
        << "the coverage figure did not change";
    chromium({"--virtual-time-budget=3000", "--window-size=1250,760",
              "--screenshot=" + (dir / "dashboard.png").string(), url});
    EXPECT_GT(fs::exists(dir / "dashboard.png") ? fs::file_size(dir / "dashboard.png") : 0, 10000U);
    EXPECT_EQ(waitFor(pid, 120s), 0) << readAll(dir / "swarm.log");
    EXPECT_TRUE(fs::exists(dir / "run" / "snapshot_end.png"));
}

TEST(SwarmRun, EachBaselineControllerRunsAsProcessesAndMeasuresWhatTheSimulatorDoes) {
    // BAPS's robots only move when their pheromone meets (spread out, each stands on its own), so BAPS
    // starts concentrated, on the problem whose area also grows under it: the world's field covers both. So
    // does disperse, the example of docs/controllers.md's "Your own controller", which only parts robots.
    const std::pair<std::string, std::string> runs[] = {{"vfa", "paper/p01"},
                                                        {"oavfa", "paper/p01"},
                                                        {"kmeans-dcc", "paper/p01"},
                                                        {"baps", "paper/p10"},
                                                        {"disperse", "paper/p10"}};
    for (const auto& [controller, scenario] : runs) {
        const fs::path dir = scratch("baseline-" + controller);
        const pid_t pid =
            spawnSwarm({"run", scenario, "--controller", controller, "--agents", "12", "--max-ticks", "300",
                        "--domain", "88", "--out", (dir / "run").string(), "--quiet", "--max-seconds", "150"},
                       dir / "swarm.log");
        ASSERT_EQ(waitFor(pid, 180s), 0) << readAll(dir / "swarm.log");
        const std::string summary = readAll(dir / "run" / "summary.json");
        EXPECT_NE(summary.find("\"controller\": \"" + controller + "\""), std::string::npos) << summary;
        EXPECT_EQ(jsonNumber(summary, "alive"), 12) << summary;
        // It converged, or ran to its tick limit.
        EXPECT_TRUE(!std::isnan(jsonNumber(summary, "convergence_tick")) ||
                    jsonNumber(summary, "ticks") == 300)
            << summary;
        // Its coverage is one the simulator reaches. Real timing perturbs a run as another seed would: a
        // BAPS run, which never settles, moved 12 % less under CI's load (5 overrun ticks) and ended 3.6
        // points below seed 1's simulation, inside the 8 seeds' 26-34 %. So the bar is the simulator's
        // range over seeds, widened by 2 points; a controller that does not work in processes falls far
        // outside it on p10, where the robots start together at 4 % (on p01 they start spread out, and the
        // distance below tells).
        const SimulatedRange simulated = simulatedOverSeeds(scenario, controller, 8);
        EXPECT_GE(jsonNumber(summary, "coverage_rate"), simulated.coverageMin - 0.02)
            << controller << ": " << summary;
        EXPECT_LE(jsonNumber(summary, "coverage_rate"), simulated.coverageMax + 0.02)
            << controller << ": " << summary;
        // And it moved as the simulated robots do, not sat where it started (a BAPS robot alone stands).
        EXPECT_GT(jsonNumber(summary, "total_distance"), 0.5 * simulated.distanceMin)
            << controller << ": " << summary;
        EXPECT_TRUE(processesWith({"--domain 88"}).empty());
    }
}

namespace {

/// `swarm run circle` with 24 robots, 4 to a process, for 300 ticks on `domain`, its run directory in
/// dir/run.
pid_t spawnTwentyFourRobotsInSixProcesses(const fs::path& dir, int domain) {
    return spawnSwarm(
        {"run", "circle", "--agents", "24", "--robots-per-process", "4", "--max-ticks", "300", "--domain",
         std::to_string(domain), "--out", (dir / "run").string(), "--quiet", "--max-seconds", "150"},
        dir / "swarm.log");
}

}  // namespace

TEST(SwarmRunSharedProcesses, RobotsSharingProcessesCoverTheCircleAsTheSimulatorDoes) {
    const fs::path dir = scratch("shared-processes");
    const pid_t pid = spawnTwentyFourRobotsInSixProcesses(dir, 94);
    ASSERT_EQ(waitFor(pid, 180s), 0) << readAll(dir / "swarm.log");
    EXPECT_NE(readAll(dir / "swarm.log").find("24 robots in 6 agent processes"), std::string::npos)
        << readAll(dir / "swarm.log");
    const std::string summary = readAll(dir / "run" / "summary.json");
    EXPECT_EQ(jsonNumber(summary, "alive"), 24) << summary;
    EXPECT_EQ(jsonNumber(summary, "agent_processes"), 6) << summary;
    EXPECT_FALSE(std::isnan(jsonNumber(summary, "convergence_tick"))) << summary;
    // Robots that share a process decide as their own processes would: within 3 points of swarm sim.
    swarm::config::Overrides same;
    same.agents = 24;
    same.maxTicks = 300;
    const auto spec = swarm::config::loadScenario(kSource + "/scenarios/circle.textproto", same);
    ASSERT_TRUE(spec) << spec.error();
    const double simulated = swarm::sim::runScenario(spec.value(), {}).summary.final.coverageRate;
    EXPECT_NEAR(jsonNumber(summary, "coverage_rate"), simulated, 0.03) << summary;
    EXPECT_TRUE(processesWith({"--domain 94"}).empty());
}

TEST(SwarmRunSharedProcesses, AKilledProcessLosesAllItsRobotsAndTheRunGoesOn) {
    const fs::path dir = scratch("shared-processes-kill");
    const pid_t pid = spawnTwentyFourRobotsInSixProcesses(dir, 95);
    std::string log;
    ASSERT_TRUE(waitForLine(dir / "run" / "logs" / "world.log", std::regex("tick 0 in"), 60s, log)) << log;
    std::this_thread::sleep_for(3s);
    const pid_t victim = theProcessWith({"swarm-agent", "--domain 95", "--participant-id 3 "});
    ASSERT_GT(victim, 0);
    std::string cmdline = readAll(fs::path("/proc") / std::to_string(victim) / "cmdline");
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    std::smatch ids;
    ASSERT_TRUE(std::regex_search(cmdline, ids, std::regex("--id ([0-9,]+) "))) << cmdline;
    kill(victim, SIGKILL);
    std::vector<std::string> robots;
    std::stringstream list(ids[1].str());
    for (std::string id; std::getline(list, id, ',');) {
        robots.push_back(id);
    }
    ASSERT_EQ(robots.size(), 4u) << cmdline;
    for (const std::string& robot : robots) {
        EXPECT_TRUE(
            waitForLine(dir / "run" / "events.log", std::regex(" lost agent=" + robot + " "), 10s, log)
                .has_value())
            << "robot " << robot << ": " << log;
    }
    EXPECT_EQ(waitFor(pid, 150s), 0) << readAll(dir / "swarm.log");
    EXPECT_EQ(jsonNumber(readAll(dir / "run" / "summary.json"), "alive"), 20);
    EXPECT_TRUE(processesWith({"--domain 95"}).empty());
}
