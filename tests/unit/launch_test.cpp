// The launcher's pure parts: which runs it refuses, the command line of every process, and what it does
// when a process ends.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <set>
#include <thread>

#include "swarm/app/exit_code.hpp"
#include "swarm/config/scenario.hpp"
#include "swarm/launch/process_plan.hpp"
#include "swarm/launch/run_watch.hpp"
#include "swarm/launch/supervisor.hpp"
#include "test_support.hpp"

namespace swarm::launch {
namespace {

using Args = std::vector<std::string>;

config::ScenarioSpec twelveAgents() {
    config::ScenarioSpec spec;
    spec.name = "circle";
    spec.agents = 12;
    spec.seed = 4;
    spec.maxTicks = 300;
    return spec;
}

RunPlacement onThisHost() {
    RunPlacement at;
    at.binDir = "/opt/bin";
    at.scenarioPath = "/s/circle.textproto";
    at.runDir = "/runs/r";
    at.network.domain = 7;
    at.network.transport = dds::Transport::Shm;
    at.network.qosFile = "/q/swarm_qos.xml";
    return at;
}

/// The value after `flag` in `argv`, or "" when the flag is absent.
std::string valueOf(const Args& argv, const std::string& flag) {
    const auto at = std::find(argv.begin(), argv.end(), flag);
    return at != argv.end() && at + 1 != argv.end() ? *(at + 1) : "";
}

bool has(const Args& argv, const std::string& flag) {
    return std::find(argv.begin(), argv.end(), flag) != argv.end();
}

TEST(ProcessPlan, AnAgentGetsItsIdItsParticipantIdsItsBodyFileAndTheRunsNetwork) {
    RunOptions options;
    options.maxSeconds = 600;
    const ProcessPlan plan(options, twelveAgents(), onThisHost());
    const ProcessSpec agent = plan.agent(3);
    EXPECT_EQ(agent.name, "agent-3");
    EXPECT_EQ(agent.argv,
              (Args{"/opt/bin/swarm-agent", "--interface", "127.0.0.1", "--domain", "7", "--transport", "shm",
                    "--qos", "/q/swarm_qos.xml", "--max-seconds", "630.000000", "--id", "3",
                    "--participant-id", "5", "--spare-participant-id", "23", "--body-dir", "/runs/r/logs"}));
    EXPECT_EQ(agent.logFile, "/runs/r/logs/agent-3.log");
    EXPECT_EQ(agent.netnsPath, "");
    EXPECT_EQ(agent.niceness, kAgentNiceness) << "below the world and the monitor, which serve every agent";
}

TEST(ProcessPlan, RobotsSharingProcessesAreEachInOneProcessAndAProcessIsAParticipantWithItsIdentity) {
    auto loaded = config::loadScenario(test::sourcePath("scenarios/circle.textproto"));
    ASSERT_TRUE(loaded) << loaded.error();
    config::ScenarioSpec spec = loaded.value();
    spec.agents = 30;
    RunOptions options;
    options.robotsPerProcess = 4;
    RunPlacement at = onThisHost();
    at.keysDir = "/runs/r/keys";
    const ProcessPlan plan(options, spec, at);

    ASSERT_EQ(plan.ids().agents, 8) << "30 robots, 4 to a process: 7 of 4 and one of 2";
    std::multiset<std::uint32_t> everyRobot;
    for (int p = 0; p < plan.ids().agents; ++p) {
        const ProcessSpec agent = plan.agent(p);
        EXPECT_EQ(agent.name, "agent-" + std::to_string(p));
        EXPECT_EQ(valueOf(agent.argv, "--participant-id"), std::to_string(ParticipantIds::agent(p)));
        EXPECT_EQ(valueOf(agent.argv, "--security-identity"), agent.name);
        std::string expected;
        for (const std::uint32_t id : plan.robotsOf(p)) {
            everyRobot.insert(id);
            if (!expected.empty()) {
                expected += ',';
            }
            expected += std::to_string(id);
        }
        EXPECT_EQ(valueOf(agent.argv, "--id"), expected);
    }
    EXPECT_EQ(everyRobot.size(), 30u);
    EXPECT_EQ(std::set<std::uint32_t>(everyRobot.begin(), everyRobot.end()).size(), 30u) << "each robot once";
    EXPECT_EQ(plan.robotsOf(7).size(), 2u);
}

TEST(ProcessPlan, TheWorldRunsTheScenarioWithItsStateAndARestartedOneTakesAFreshParticipantId) {
    RunOptions options;
    options.overrides.controller = "vfa";
    options.overrides.lossProbability = 0.2;
    const ProcessPlan plan(options, twelveAgents(), onThisHost());
    const ProcessSpec first = plan.world();
    EXPECT_EQ(first.argv.at(0), "/opt/bin/swarm-world");
    EXPECT_TRUE(has(first.argv, "/s/circle.textproto"));
    EXPECT_EQ(valueOf(first.argv, "--agents"), "12");
    EXPECT_EQ(valueOf(first.argv, "--seed"), "4");
    EXPECT_EQ(valueOf(first.argv, "--max-ticks"), "300");
    EXPECT_EQ(valueOf(first.argv, "--state"), "/runs/r/logs/world.state");
    EXPECT_TRUE(has(first.argv, "--await-monitor")) << "swarm run always starts a monitor";
    EXPECT_EQ(valueOf(first.argv, "--controller"), "vfa");
    EXPECT_EQ(valueOf(first.argv, "--loss"), "0.200000") << "the world publishes the link model";
    EXPECT_FALSE(has(first.argv, "--join-timeout")) << "the world's own default";
    EXPECT_EQ(valueOf(first.argv, "--participant-id"), "0");
    EXPECT_EQ(first.logFile, "/runs/r/logs/world.log");

    // Not the dead one's id (its ports are known to the others until its lease ends), nor an agent's.
    EXPECT_EQ(valueOf(plan.world(1).argv, "--participant-id"), "17");
    EXPECT_EQ(valueOf(plan.world(2).argv, "--participant-id"), "18");
    EXPECT_EQ(first.argv.size(), plan.world(1).argv.size())
        << "the same arguments: it resumes from its state";
}

TEST(ProcessPlan, AMonitorWritesToTheLaunchersOutputAndARestartedOneContinuesTheRecord) {
    RunOptions options;
    options.quiet = true;
    options.webPort = 8080;
    const ProcessPlan plan(options, twelveAgents(), onThisHost());
    const ProcessSpec first = plan.monitor();
    EXPECT_EQ(first.logFile, "");
    EXPECT_EQ(valueOf(first.argv, "--out"), "/runs/r");
    EXPECT_EQ(valueOf(first.argv, "--web"), "8080");
    EXPECT_TRUE(has(first.argv, "--quiet"));
    EXPECT_EQ(valueOf(first.argv, "--participant-id"), "1");
    EXPECT_FALSE(has(first.argv, "--resume"));
    const ProcessSpec again = plan.monitor(1);
    EXPECT_EQ(valueOf(again.argv, "--participant-id"), "14");
    EXPECT_TRUE(has(again.argv, "--resume"));
}

TEST(ProcessPlan, NoTwoProcessesOfARunEverShareAParticipantId) {
    for (const int agents : {1, 12, 100, 1000}) {
        const ParticipantIds ids{agents};
        std::set<int> seen = {ParticipantIds::world(), ParticipantIds::monitor()};
        for (int i = 0; i < agents; ++i) {
            seen.insert(ParticipantIds::agent(i));
            seen.insert(ids.spareAgent(i));
        }
        for (int n = 1; n <= kMaxRestarts; ++n) {
            seen.insert(ids.restartedMonitor(n));
            seen.insert(ids.restartedWorld(n));
        }
        EXPECT_EQ(static_cast<int>(seen.size()), ids.count()) << agents << " agents";
        EXPECT_EQ(*seen.rbegin(), ids.count() - 1) << "ids 0..count-1, no gap";
        EXPECT_GE(ids.domainsSpanned() * dds::kParticipantIdsPerDomain, ids.count());
        EXPECT_LT((ids.domainsSpanned() - 1) * dds::kParticipantIdsPerDomain, ids.count());
    }
}

TEST(ProcessPlan, ASecuredRunGivesEveryProcessTheKeysAndAgentsAWayToJoinAgain) {
    RunOptions options;
    options.secure = true;
    RunPlacement at = onThisHost();
    at.network.transport = dds::Transport::Udp;
    at.keysDir = "/runs/r/keys";
    const ProcessPlan plan(options, twelveAgents(), at);
    for (const ProcessSpec& p : {plan.world(), plan.monitor(), plan.agent(0)}) {
        EXPECT_EQ(valueOf(p.argv, "--security-dir"), "/runs/r/keys") << p.name;
    }
    EXPECT_EQ(valueOf(plan.agent(0).argv, "--rejoin-after"), std::to_string(kSecureRejoinAfterSeconds));
    // The world waits for the staggered start and two agents joining again on top of its default.
    EXPECT_GT(std::stod(valueOf(plan.world().argv, "--join-timeout")), 12 * kSecureAgentStaggerMs / 1000.0);
}

TEST(ProcessPlan, WithMailboxesEveryProcessPostsIntoThemAndOnlyWithout) {
    RunPlacement at = onThisHost();
    at.network.transport = dds::Transport::Udp;
    const auto hasFlag = [](const Args& argv) {
        return std::find(argv.begin(), argv.end(), "--mailboxes") != argv.end();
    };
    EXPECT_FALSE(hasFlag(ProcessPlan(RunOptions{}, twelveAgents(), at).agent(0).argv));
    at.network.mailboxes = dds::Mailboxes::Post;
    const ProcessPlan plan(RunOptions{}, twelveAgents(), at);
    for (const ProcessSpec& p : {plan.world(), plan.monitor(), plan.agent(0), plan.agent(11)}) {
        EXPECT_TRUE(hasFlag(p.argv)) << p.name;
    }
}

TEST(ProcessPlan, WithADiscoveryServerEveryProcessIsItsClientAndTheServerRunsOnTheWorldsHost) {
    RunOptions options;
    RunPlacement at = onThisHost();
    at.network.transport = dds::Transport::Udp;
    at.discoveryServer = "127.0.0.1:7400";
    const ProcessPlan plan(options, twelveAgents(), at);
    EXPECT_EQ(valueOf(plan.agent(5).argv, "--discovery-server"), "127.0.0.1:7400");
    EXPECT_EQ(valueOf(plan.world().argv, "--discovery-server"), "127.0.0.1:7400");
    const ProcessSpec server = plan.discoveryServer(7400);
    EXPECT_EQ(server.argv.at(0), kDiscoveryServerBinary);
    EXPECT_EQ(valueOf(server.argv, "-p"), "7400");
    EXPECT_EQ(valueOf(server.argv, "-l"), "127.0.0.1");
    EXPECT_EQ(server.logFile, "/runs/r/logs/discovery-server.log");
}

TEST(ProcessPlan, InTheNetworkLabEachProcessRunsInItsNamespaceAndTheDelayerServesTheAgents) {
    RunOptions options;
    options.netns = true;
    RunPlacement at = onThisHost();
    at.network.transport = dds::Transport::Udp;
    at.kernel.lossProbability = 0.1;
    at.worldHost = {"/run/netns/w", "10.77.0.2"};
    at.monitorHost = {"/run/netns/m", "10.77.0.3"};
    for (int i = 0; i < 12; ++i) {
        at.agentHosts.push_back({"/run/netns/a" + std::to_string(i), "10.77.128." + std::to_string(i + 1)});
    }
    {
        const ProcessPlan lossOnly(options, twelveAgents(), at);
        EXPECT_FALSE(lossOnly.delayer({"/run/netns/a0"})) << "loss alone is iptables': no delayer";
        EXPECT_EQ(valueOf(lossOnly.monitor().argv, "--kernel-loss"), "0.100000") << "recorded by the monitor";
    }
    at.kernel.delayMs = 50;
    const ProcessPlan plan(options, twelveAgents(), at);
    const ProcessSpec agent = plan.agent(4);
    EXPECT_EQ(agent.netnsPath, "/run/netns/a4");
    EXPECT_EQ(valueOf(agent.argv, "--interface"), "10.77.128.5");
    EXPECT_EQ(plan.world().netnsPath, "/run/netns/w");
    EXPECT_EQ(valueOf(plan.monitor().argv, "--interface"), "10.77.0.3");
    const auto delayer = plan.delayer({"/run/netns/a0", "/run/netns/a1"});
    ASSERT_TRUE(delayer);
    EXPECT_EQ(delayer->argv.at(0), "/opt/bin/swarm-netdelay");
    EXPECT_EQ(Args(delayer->argv.end() - 3, delayer->argv.end()),
              (Args{"--netns", "/run/netns/a0", "/run/netns/a1"}));
}

TEST(CheckRun, FlagsThatDoNotGoTogetherAreRefusedWithTheReason) {
    const config::ScenarioSpec spec = twelveAgents();
    RunOptions secureShm;
    secureShm.secure = true;
    secureShm.transport = dds::Transport::Shm;
    EXPECT_NE(checkRun(secureShm, spec).error().find("--secure runs over UDP"), std::string::npos);
    RunOptions secureServer;
    secureServer.secure = true;
    secureServer.discoveryServer = true;
    EXPECT_NE(checkRun(secureServer, spec).error().find("simple discovery only"), std::string::npos);
    RunOptions labServer;
    labServer.netns = true;
    labServer.discoveryServer = true;
    EXPECT_FALSE(checkRun(labServer, spec));
    RunOptions labWeb;
    labWeb.netns = true;
    labWeb.webPort = 8080;
    EXPECT_FALSE(checkRun(labWeb, spec));
    RunOptions labShm;
    labShm.netns = true;
    labShm.transport = dds::Transport::Shm;
    EXPECT_NE(checkRun(labShm, spec).error().find("would bypass the kernel"), std::string::npos);
    RunOptions labMailboxes;
    labMailboxes.netns = true;
    labMailboxes.mailboxes = true;
    EXPECT_NE(checkRun(labMailboxes, spec).error().find("--mailboxes does not go with --netns"),
              std::string::npos);
    RunOptions shmMailboxes;
    shmMailboxes.mailboxes = true;
    shmMailboxes.transport = dds::Transport::Shm;
    EXPECT_NE(checkRun(shmMailboxes, spec).error().find("--mailboxes carry UDP's user data"),
              std::string::npos);
    RunOptions serverShm;
    serverShm.discoveryServer = true;
    serverShm.transport = dds::Transport::Shm;
    EXPECT_FALSE(checkRun(serverShm, spec));

    config::ScenarioSpec many = spec;
    many.agents = kMaxRunAgents + 1;
    EXPECT_NE(checkRun(RunOptions{}, many)
                  .error()
                  .find("agents: 1001 robots need 1001 agent processes, more "
                        "than the 1000"),
              std::string::npos);
    RunOptions shared;
    shared.robotsPerProcess = 2;
    EXPECT_TRUE(checkRun(shared, many)) << "1001 robots in 501 processes";
    many.agents = 2001;
    EXPECT_NE(checkRun(shared, many).error().find("in groups of 2 need 1001 agent processes"),
              std::string::npos);
    RunOptions sharedLab;
    sharedLab.robotsPerProcess = 2;
    sharedLab.netns = true;
    sharedLab.transport = dds::Transport::Udp;
    EXPECT_NE(checkRun(sharedLab, spec).error().find("--robots-per-process does not go with --netns"),
              std::string::npos);
}

TEST(CheckRun, ASecuredRunIsUdpWithSimpleDiscoveryWhateverItsSize) {
    RunOptions secure;
    secure.secure = true;
    config::ScenarioSpec spec = twelveAgents();
    spec.agents = 200;
    const auto choice = checkRun(secure, spec);
    ASSERT_TRUE(choice) << choice.error();
    EXPECT_EQ(choice.value().transport, dds::Transport::Udp);
    EXPECT_FALSE(choice.value().discoveryServer);
}

using Clock = RunWatch::Clock;
constexpr int kKilled = 128 + 9;

TEST(RunWatch, AKilledMonitorIsStartedAgainUpToThreeTimesThenTheRunFails) {
    const Clock::time_point t0{};
    RunWatch run(t0, std::chrono::seconds(600));
    for (int n = 1; n <= kMaxRestarts; ++n) {
        EXPECT_EQ(run.ended(Role::Monitor, kKilled, false, t0), Step::RestartMonitor);
        EXPECT_EQ(run.monitorRestarts(), n);
    }
    EXPECT_EQ(run.ended(Role::Monitor, kKilled, false, t0), Step::End);
    EXPECT_EQ(run.exitCode(), app::kExitFailure);
}

TEST(RunWatch, AMonitorThatExitsEndsTheRunWithItsVerdict) {
    const Clock::time_point t0{};
    RunWatch done(t0, std::chrono::seconds(600));
    EXPECT_EQ(done.ended(Role::Monitor, 0, false, t0), Step::End);
    EXPECT_EQ(done.exitCode(), app::kExitOk);
    RunWatch nothing(t0, std::chrono::seconds(600));
    EXPECT_EQ(nothing.ended(Role::Monitor, app::kExitNothingRecorded, false, t0), Step::End)
        << "an exit, not a death: started again it would do the same";
    EXPECT_EQ(nothing.exitCode(), app::kExitFailure);
}

TEST(RunWatch, AKilledWorldIsStartedAgainAndAWorldThatEndedGivesTheMonitorItsGrace) {
    const Clock::time_point t0{};
    RunWatch run(t0, std::chrono::seconds(600));
    EXPECT_EQ(run.ended(Role::World, kKilled, false, t0), Step::RestartWorld);
    EXPECT_EQ(run.worldRestarts(), 1);
    const Clock::time_point end = t0 + std::chrono::seconds(30);
    EXPECT_EQ(run.ended(Role::World, 0, false, end), Step::Continue) << "the monitor writes the record now";
    EXPECT_EQ(run.tick(end + kMonitorGrace - std::chrono::milliseconds(1)), Step::Continue);
    // A monitor killed in its grace is started again with a grace of its own.
    const Clock::time_point killed = end + std::chrono::seconds(5);
    EXPECT_EQ(run.ended(Role::Monitor, kKilled, false, killed), Step::RestartMonitor);
    EXPECT_EQ(run.tick(end + kMonitorGrace + std::chrono::milliseconds(1)), Step::Continue);
    EXPECT_EQ(run.tick(killed + kMonitorGrace + std::chrono::milliseconds(1)), Step::End);
    EXPECT_EQ(run.exitCode(), app::kExitFailure);
    EXPECT_NE(run.why().find("had not finished"), std::string::npos) << run.why();
}

TEST(RunWatch, NothingIsStartedAgainWhileTheUserStopsTheRun) {
    const Clock::time_point t0{};
    RunWatch run(t0, std::chrono::seconds(600));
    EXPECT_EQ(run.ended(Role::World, kKilled, true, t0), Step::Continue);
    EXPECT_EQ(run.worldRestarts(), 0);
    EXPECT_EQ(run.ended(Role::Monitor, kKilled, true, t0), Step::End);
    EXPECT_EQ(run.monitorRestarts(), 0);
}

TEST(RunWatch, ALostAgentIsTheMonitorsToReportAndALostDelayerEndsTheRun) {
    const Clock::time_point t0{};
    RunWatch run(t0, std::chrono::seconds(600));
    EXPECT_EQ(run.ended(Role::Agent, kKilled, false, t0), Step::Continue);
    EXPECT_EQ(run.ended(Role::DiscoveryServer, 1, false, t0), Step::Continue);
    EXPECT_EQ(run.ended(Role::Delayer, 1, false, t0), Step::End);
    EXPECT_EQ(run.exitCode(), app::kExitFailure);
    EXPECT_NE(run.why().find("netdelay"), std::string::npos) << run.why();
}

TEST(RunWatch, ARunLongerThanMaxSecondsEnds) {
    const Clock::time_point t0{};
    RunWatch run(t0, std::chrono::seconds(60));
    EXPECT_EQ(run.tick(t0 + std::chrono::seconds(59)), Step::Continue);
    EXPECT_EQ(run.tick(t0 + std::chrono::seconds(61)), Step::End);
    EXPECT_NE(run.why().find("--max-seconds 60"), std::string::npos) << run.why();
}

/// Runs `script` under sh as a supervised child, to its end.
Supervisor::Child ranToItsEnd(Supervisor& supervisor, const std::string& script, const std::string& log) {
    const int index = supervisor.start("child", {"/bin/sh", "-c", script}, log).value();
    while (supervisor.children()[static_cast<std::size_t>(index)].running) {
        supervisor.reap();
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return supervisor.children()[static_cast<std::size_t>(index)];
}

TEST(Supervisor, AChildsEndIsItsStatusOrItsSignalWithWhatItsLogLastSaidAndWhetherItCrashed) {
    const std::filesystem::path dir = test::scratchDir("supervisor-ends");
    Supervisor supervisor(dir.string());
    const std::string exitedLog = (dir / "exited.log").string();
    const Supervisor::Child exited = ranToItsEnd(
        supervisor, "echo '[2026-12-24 06:00:00.000] [error] world: no scenario'; echo bye; exit 3",
        exitedLog);
    EXPECT_EQ(exited.status, 3);
    EXPECT_EQ(howItEnded(exited), "status 3");
    EXPECT_EQ(lastWords(exitedLog, exited), "world: no scenario") << "an exit is explained by its error";
    // What a failed assertion in a library prints, then abort(3).
    const std::string abortedLog = (dir / "aborted.log").string();
    const Supervisor::Child aborted = ranToItsEnd(
        supervisor, "echo 'world: PDP.cpp:1140: Assertion failed.'; echo; kill -ABRT $$", abortedLog);
    EXPECT_EQ(aborted.status, 128 + SIGABRT);
    EXPECT_EQ(howItEnded(aborted), "SIGABRT");
    EXPECT_EQ(lastWords(abortedLog, aborted), "world: PDP.cpp:1140: Assertion failed.");
    EXPECT_TRUE(crashed(aborted));
    EXPECT_FALSE(crashed(exited));
    const Supervisor::Child killed = ranToItsEnd(supervisor, "kill -KILL $$", (dir / "killed.log").string());
    EXPECT_EQ(howItEnded(killed), "SIGKILL");
    EXPECT_FALSE(crashed(killed)) << "stopped by someone, not crashed";
}

}  // namespace
}  // namespace swarm::launch
