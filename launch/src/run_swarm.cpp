// `swarm run`: a distributed run on this host. World, monitor and one agent per robot as separate
// processes talking Fast DDS on the run's own domain; this process only starts, watches and stops them.
#include "swarm/launch/run_swarm.hpp"

#include <netinet/in.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string_view>
#include <thread>

#include "swarm/app/exit_code.hpp"
#include "swarm/app/network_flags.hpp"
#include "swarm/app/process.hpp"
#include "swarm/app/run_scenario.hpp"
#include "swarm/config/data_dir.hpp"
#include "swarm/core/limits.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/launch/domain_lock.hpp"
#include "swarm/launch/network_choice.hpp"
#include "swarm/launch/security_kit.hpp"
#include "swarm/launch/supervisor.hpp"
#include "swarm/netlab/kernel_impairment.hpp"
#include "swarm/netlab/netns_lab.hpp"
#include "swarm/world/join_book.hpp"

namespace swarm::launch {
namespace {

namespace fs = std::filesystem;

constexpr const char* kDiscoveryServerBinary = "/usr/bin/fast-discovery-server";
constexpr int kStopGraceMs = 3000;
constexpr int kMonitorGraceMs = 10000;
// A monitor or world that keeps dying is not helped by more restarts.
constexpr int kMaxRestarts = 3;
// Secured participants that discover several others at once lost handshakes in Fast DDS 2.9.1
// (docs/security.md): agents of a secured run start one at a time.
constexpr int kSecureAgentStaggerMs = 300;
// ... and an agent that has not heard the world this long after joining joins again.
constexpr int kSecureRejoinAfterSeconds = 8;
// Agents run at a lower CPU priority than the world, the monitor and the discovery server: those few
// processes serve every agent, and when hundreds of agents share two cores a fair share starved them
// (at 200 agents the world's sockets dropped 95 000 datagrams while the agents assembled; docs/dds.md).
constexpr int kAgentNiceness = 10;

std::string selfDir() {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? std::string(".") : exe.parent_path().string();
}

/// The message of the last "[error]" line of a process's log (spdlog's format), or "".
std::string lastErrorLine(const fs::path& log) {
    std::ifstream in(log);
    std::string line;
    std::string last;
    constexpr std::string_view kMark = "[error] ";
    while (std::getline(in, line)) {
        if (const auto at = line.find(kMark); at != std::string::npos) {
            last = line.substr(at + kMark.size());
        }
    }
    return last;
}

int freeUdpPort() {
    const int s = socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    address.sin_port = 0;
    socklen_t length = sizeof address;
    int port = -1;
    if (s >= 0 && bind(s, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0 &&
        getsockname(s, reinterpret_cast<sockaddr*>(&address), &length) == 0) {
        port = ntohs(address.sin_port);
    }
    if (s >= 0) {
        close(s);
    }
    return port;
}

/// Whether a child that ended should be started again: only one that died by a signal (killed, or
/// crashed); one that exited on its own meant to, and would do the same again.
bool diedBySignal(const Supervisor::Child& child) {
    return child.status > 128;
}

std::string defaultRunDir(const std::string& name) {
    const std::time_t now = std::time(nullptr);
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
    return (fs::path("runs") / (name + "-" + stamp)).string();
}

}  // namespace

int runSwarm(const RunOptions& options) {
    const std::string scenarioPath = fs::absolute(config::resolveScenarioPath(options.scenario)).string();
    auto loaded = config::loadScenario(scenarioPath, options.overrides);
    if (!loaded) {
        std::cerr << loaded.error() << "\n";
        return app::kExitBadInput;
    }
    const config::ScenarioSpec& spec = loaded.value();
    if (spec.agents > kMaxRunAgents) {
        std::cerr << scenarioPath << ": agents: " << spec.agents << " is more than the " << kMaxRunAgents
                  << " agent processes swarm run starts on one host (--agents N to run fewer; swarm sim "
                     "simulates up to "
                  << core::kMaxAgents << " robots)\n";
        return app::kExitBadInput;
    }
    dds::NetworkOptions network = options.network;
    if (options.netns) {
        if (options.discoveryServer) {
            // Tried: with the server in the world's namespace no client ever matched (0 of 31 joined in
            // 60 s); simple discovery over the bridge's multicast works (docs/network.md).
            std::cerr << "--netns does not work with --discovery-server yet: leave it out (simple discovery "
                         "runs over the bridge)\n";
            return app::kExitBadInput;
        }
        if (options.webPort) {
            // The monitor's namespace is not reachable from this host's browser.
            std::cerr << "--netns does not work with --web yet: the monitor runs in a namespace of its own\n";
            return app::kExitBadInput;
        }
        if (const std::string why = netlab::NetnsLab::unavailableReason(); !why.empty()) {
            std::cerr << "swarm run --netns " << why << "\n";
            return app::kExitBadInput;
        }
    }
    if (options.discoveryServer && options.transport == dds::Transport::Shm) {
        std::cerr << "--discovery-server needs --transport udp (the server is reached over UDP)\n";
        return app::kExitBadInput;
    }
    // --netns runs UDP (shared memory would bypass the kernel); otherwise the flags, or the swarm's size.
    if (options.secure && options.transport == dds::Transport::Shm) {
        // Measured at 12 agents: in 3 of 8 secured runs on shared memory two agents never completed the
        // handshake with the world (no error from Fast DDS), where 8 of 8 over UDP did (docs/security.md).
        std::cerr << "--secure runs over UDP: with shared memory, Fast DDS 2.9.1 lost the authentication of "
                     "some agents (leave --transport out, or give udp)\n";
        return app::kExitBadInput;
    }
    // Secured runs are UDP with simple discovery (docs/security.md), whatever the swarm's size.
    const NetworkChoice choice =
        chooseNetwork(spec.agents, options.secure ? std::optional(dds::Transport::Udp) : options.transport,
                      options.discoveryServer, options.netns);
    network.transport = choice.transport;
    if (options.secure && choice.discoveryServer) {
        // The server would need a certificate of its own and fast-discovery-server a profile to load it.
        std::cerr << "--secure runs with simple discovery only, not with --discovery-server\n";
        return app::kExitBadInput;
    }
    network.qosFile = fs::absolute(network.qosFile).string();  // the children run in logs/

    // Every process gets an explicit participant id (world 0, monitor 1, agent i: i + 2, and after them
    // one for each restart of the monitor and of the world, then a spare for each agent: a restarted
    // process does not take the ports of the dead one, which the others still know until its lease ends);
    // ids past 120 use the next domain's ports, so a big run holds the locks of as many domains as it spans.
    const int firstRestartId = spec.agents + 2;
    const int firstSpareAgentId = firstRestartId + 2 * kMaxRestarts;
    const int processes = firstSpareAgentId + spec.agents;
    const int domainsSpanned =
        (processes + dds::kParticipantIdsPerDomain - 1) / dds::kParticipantIdsPerDomain;
    DomainLease domains;
    if (options.domain) {
        if (!domains.lock(*options.domain, domainsSpanned)) {
            std::cerr << "DDS domain " << *options.domain
                      << (domainsSpanned > 1 ? " (and the next " + std::to_string(domainsSpanned - 1) + ")"
                                             : "")
                      << " is in use by another swarm run on this host, or beyond " << dds::kMaxDomainId
                      << "\n";
            return app::kExitBadInput;
        }
    } else if (!domains.lockAnyFree(domainsSpanned, getpid())) {
        std::cerr << "no free DDS domain id (1.." << dds::kMaxDomainId << ") on this host\n";
        return app::kExitFailure;
    }
    network.domain = domains.first();

    const fs::path runDir = fs::absolute(options.outDir.value_or(defaultRunDir(spec.name)));
    const fs::path logDir = runDir / "logs";
    std::error_code ec;
    fs::create_directories(logDir, ec);
    if (ec) {
        std::cerr << runDir.string() << ": cannot create the run directory: " << ec.message() << "\n";
        return app::kExitFailure;
    }
    const fs::path keysDir = runDir / "keys";
    if (options.secure) {
        std::vector<std::string> identities = {"world", "monitor"};
        for (int i = 0; i < spec.agents; ++i) {
            identities.push_back("agent-" + std::to_string(i));
        }
        if (auto made = makeSecurityKit(keysDir.string(), network.domain, identities); !made) {
            std::cerr << made.error() << "\n";
            return app::kExitFailure;
        }
        std::printf(
            "swarm run: DDS Security: a certificate authority for this run and %zu certificates in %s "
            "(%s)\n",
            identities.size(), keysDir.string().c_str(),
            options.keepKeys ? "kept after the run" : "removed after the run; --keep-keys keeps them");
    }
    const std::string bin = selfDir();
    for (const char* program : {"swarm-world", "swarm-agent", "swarm-monitor"}) {
        if (!fs::exists(fs::path(bin) / program)) {
            std::cerr << (fs::path(bin) / program).string() << " is missing: build all targets\n";
            return app::kExitFailure;
        }
    }

    // The lab is made before any process starts and removed after the last has ended (it outlives the
    // supervisor below). Namespaces left by a run that was SIGKILLed are removed first.
    netlab::NetnsLab lab;
    record::KernelImpairment kernel = options.kernel;
    if (options.netns) {
        netlab::NetnsLab::removeStale();
        const auto capacity =
            netlab::NetnsLab::ensureNeighbourCapacity(processes + 1);  // + the bridge's namespace
        if (!capacity) {
            std::cerr << capacity.error() << "\n";
            return app::kExitFailure;
        }
        if (!capacity.value().empty()) {
            std::printf("swarm run: %s\n", capacity.value().c_str());
        }
        kernel.netemInKernel = netlab::NetnsLab::kernelHasNetem();
        if (auto made = netlab::NetnsLab::create(lab, {"world", "monitor"}, spec.agents, kernel); !made) {
            std::cerr << made.error() << "\n";
            return app::kExitFailure;
        }
    }
    constexpr int kWorldHost = 0;
    constexpr int kMonitorHost = 1;
    // Where a process runs: its namespace (empty: this one) and the one interface Fast DDS may use.
    struct Host {
        std::string netnsPath;
        std::string address = "127.0.0.1";
    };
    const auto infrastructureHost = [&](int index) {
        return options.netns ? Host{lab.infrastructurePath(index), lab.infrastructureAddress(index)} : Host{};
    };
    const auto agentHost = [&](int agent) {
        return options.netns ? Host{lab.agentPath(agent), lab.agentAddress(agent)} : Host{};
    };

    app::installStopHandlers();
    // A closed output pipe (`swarm run ... | head`) must not kill us before we clean up; the children
    // inherit the setting, so the monitor's progress lines cannot kill it either.
    std::signal(SIGPIPE, SIG_IGN);
    Supervisor supervisor(logDir.string());
    std::vector<std::string> common = {"--domain",      std::to_string(network.domain),
                                       "--transport",   dds::transportName(network.transport),
                                       "--qos",         network.qosFile,
                                       "--max-seconds", std::to_string(options.maxSeconds + 30)};
    if (choice.discoveryServer) {
        // On the world's host: it is there from the start to the end of the run.
        const Host host = infrastructureHost(kWorldHost);
        const int port = freeUdpPort();
        const int server = supervisor.start(
            "discovery-server",
            {kDiscoveryServerBinary, "-i", "0", "-l", host.address, "-p", std::to_string(port), "-x",
             std::string(dds::kDiscoveryServerProfile) + "@" + network.qosFile},
            (logDir / "discovery-server.log").string(), host.netnsPath);
        if (port < 0 || server < 0) {
            std::cerr << "cannot start " << kDiscoveryServerBinary << "\n";
            return app::kExitFailure;
        }
        common.push_back("--discovery-server");
        common.push_back(host.address + ":" + std::to_string(port));
    }
    if (options.secure) {
        common.insert(common.end(), {"--security-dir", keysDir.string()});
    }
    std::vector<std::string> agentExtra;
    if (options.secure) {
        agentExtra = {"--rejoin-after", std::to_string(kSecureRejoinAfterSeconds)};
    }
    const auto with = [&](std::vector<std::string> argv, const Host& host) {
        argv.insert(argv.begin() + 1, common.begin(), common.end());
        argv.insert(argv.begin() + 1, {"--interface", host.address});
        return argv;
    };
    std::printf(
        "swarm run: %s: %d agent processes + world + monitor on DDS domain %d (%s), run directory %s\n",
        spec.name.c_str(), spec.agents, network.domain, choice.describe().c_str(), runDir.string().c_str());
    if (options.netns) {
        std::printf(
            "swarm run: every process in its own network namespace on one bridge (10.77.0.0/16); "
            "between agent hosts the kernel drops %.1f %% of packets (iptables) and delays them "
            "%.1f ms ± %.1f ms (%s); tc netem is %s in this kernel\n",
            100.0 * kernel.lossProbability, kernel.delayMs, kernel.jitterMs,
            kernel.delays() ? "swarm-netdelay, NFQUEUE" : "no delayer",
            kernel.netemInKernel ? "available" : "absent");
    }
    std::fflush(stdout);

    std::vector<std::string> worldArgs = {bin + "/swarm-world",
                                          scenarioPath,
                                          "--agents",
                                          std::to_string(spec.agents),
                                          "--seed",
                                          std::to_string(spec.seed),
                                          "--max-ticks",
                                          std::to_string(spec.maxTicks)};
    worldArgs.insert(worldArgs.end(), {"--state", (runDir / "logs" / "world.state").string()});
    if (options.joinTimeoutSeconds) {
        worldArgs.insert(worldArgs.end(), {"--join-timeout", std::to_string(*options.joinTimeoutSeconds)});
    } else if (options.secure) {
        // The world's default, plus the staggered start and two agents' worth of joining again.
        const double seconds = world::defaultJoinTimeoutSeconds(spec.agents) +
                               spec.agents * kSecureAgentStaggerMs / 1000.0 + 2.0 * kSecureRejoinAfterSeconds;
        worldArgs.insert(worldArgs.end(), {"--join-timeout", std::to_string(seconds)});
    }
    if (options.overrides.controller) {
        worldArgs.insert(worldArgs.end(), {"--controller", *options.overrides.controller});
    }
    // The world publishes the link model (with these overrides) to every agent in the run control.
    for (const std::string& a : app::linkArguments(options.overrides.lossProbability,
                                                   options.overrides.latencyMs, options.overrides.jitterMs)) {
        worldArgs.push_back(a);
    }
    const auto startWorld = [&](std::optional<int> participantId) {
        std::vector<std::string> argv = with(worldArgs, infrastructureHost(kWorldHost));
        argv.insert(argv.end(), {"--participant-id", std::to_string(participantId.value_or(0))});
        return supervisor.start("world", argv, (logDir / "world.log").string(),
                                infrastructureHost(kWorldHost).netnsPath);
    };
    int world = startWorld(std::nullopt);
    std::vector<std::string> monitorArgs = {bin + "/swarm-monitor", "--out", runDir.string(),
                                            "--dds-chosen-by", choice.automatic ? "auto" : "flags"};
    if (options.quiet) {
        monitorArgs.push_back("--quiet");
    }
    if (options.webPort) {
        monitorArgs.insert(monitorArgs.end(), {"--web", std::to_string(*options.webPort)});
    }
    if (options.netns) {
        for (const std::string& a : app::kernelImpairmentArguments(kernel)) {
            monitorArgs.push_back(a);
        }
        if (kernel.netemInKernel) {
            monitorArgs.push_back("--kernel-netem");
        }
    }
    // A restarted monitor (participantId set) continues the record.
    const auto startMonitor = [&](std::optional<int> participantId) {
        std::vector<std::string> argv = with(monitorArgs, infrastructureHost(kMonitorHost));
        argv.insert(argv.end(), {"--participant-id", std::to_string(participantId.value_or(1))});
        if (participantId) {
            argv.push_back("--resume");
        }
        return supervisor.start("monitor", argv, "", infrastructureHost(kMonitorHost).netnsPath);
    };
    int monitor = startMonitor(std::nullopt);
    // A stop request while hundreds of agents are being started must not wait for the last one.
    for (int i = 0; i < spec.agents && !app::stopRequested(); ++i) {
        std::vector<std::string> agentArgs = {bin + "/swarm-agent",
                                              "--id",
                                              std::to_string(i),
                                              "--participant-id",
                                              std::to_string(i + 2),
                                              "--spare-participant-id",
                                              std::to_string(firstSpareAgentId + i),
                                              "--body",
                                              (logDir / ("agent-" + std::to_string(i) + ".body")).string()};
        agentArgs.insert(agentArgs.end(), agentExtra.begin(), agentExtra.end());
        supervisor.start("agent-" + std::to_string(i), with(agentArgs, agentHost(i)),
                         (logDir / ("agent-" + std::to_string(i) + ".log")).string(), agentHost(i).netnsPath,
                         kAgentNiceness);
        if (options.secure) {
            std::this_thread::sleep_for(std::chrono::milliseconds(kSecureAgentStaggerMs));
        }
    }
    // The delayer serves every agent namespace; without it their queued packets would be dropped.
    int delayer = -1;
    if (options.netns && kernel.delays()) {
        std::vector<std::string> delayArgs = netlab::delayerCommand(bin, kernel, spec.seed);
        delayArgs.insert(delayArgs.end(),
                         {"--max-seconds", std::to_string(options.maxSeconds + 30), "--netns"});
        for (const std::string& path : lab.agentPaths()) {
            delayArgs.push_back(path);
        }
        delayer = supervisor.start("netdelay", delayArgs, (logDir / "netdelay.log").string());
    }

    // Watch: the run ends when the monitor has written the record, on a stop request, or when a
    // process the run cannot do without dies. Once the world has ended (the run is over, or it gave up
    // on a swarm that did not assemble) the monitor has kMonitorGraceMs to write what it has.
    int exitCode = app::kExitOk;
    const auto started = std::chrono::steady_clock::now();
    auto lastScan = started - std::chrono::seconds(1);
    std::optional<std::chrono::steady_clock::time_point> monitorDeadline;
    int monitorRestarts = 0;
    int worldRestarts = 0;
    bool done = false;
    while (!done) {
        for (const int index : supervisor.reap()) {
            const Supervisor::Child& c = supervisor.children()[static_cast<std::size_t>(index)];
            if (index == monitor && diedBySignal(c) && monitorRestarts < kMaxRestarts &&
                !app::stopRequested()) {
                // A new monitor continues the record (docs/dds.md); after the world's end, it writes the
                // summary from it, within a grace of its own.
                std::printf(
                    "swarm run: the monitor died (status %d); restarting it, it continues the record\n",
                    c.status);
                std::fflush(stdout);
                monitor = startMonitor(firstRestartId + monitorRestarts++);
                if (monitorDeadline) {
                    monitorDeadline =
                        std::chrono::steady_clock::now() + std::chrono::milliseconds(kMonitorGraceMs);
                }
            } else if (index == monitor) {
                done = true;
                exitCode = c.status == 0 ? app::kExitOk : app::kExitFailure;
            } else if (index == world && diedBySignal(c) && worldRestarts < kMaxRestarts &&
                       !app::stopRequested()) {
                // Started again with the same arguments, it resumes the run from its state (docs/dds.md).
                std::printf("swarm run: the world died (status %d); restarting it, it resumes the run\n",
                            c.status);
                std::fflush(stdout);
                world = startWorld(firstRestartId + kMaxRestarts + worldRestarts++);
            } else if (index == world) {
                monitorDeadline =
                    std::chrono::steady_clock::now() + std::chrono::milliseconds(kMonitorGraceMs);
            } else if (index == delayer) {
                std::cerr << "swarm run: the " << c.name << " process ended with status " << c.status
                          << " (see " << (logDir / (c.name + ".log")).string() << ")\n";
                done = true;
                exitCode = app::kExitFailure;
            }
        }
        if (!done && monitorDeadline && std::chrono::steady_clock::now() > *monitorDeadline) {
            std::cerr << "swarm run: the monitor had not finished " << kMonitorGraceMs / 1000
                      << " s after the world ended\n";
            done = true;
            exitCode = app::kExitFailure;
        }
        if (app::stopRequested()) {
            std::printf("swarm run: stopping (the monitor writes what it has)\n");
            supervisor.signal(monitor, SIGTERM);
            const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(kStopGraceMs);
            while (supervisor.children()[static_cast<std::size_t>(monitor)].running &&
                   std::chrono::steady_clock::now() < until) {
                supervisor.reap();
                std::this_thread::sleep_for(std::chrono::milliseconds(20));
            }
            done = true;
            exitCode = app::kExitFailure;
        }
        if (std::chrono::steady_clock::now() - started > std::chrono::duration<double>(options.maxSeconds)) {
            std::cerr << "swarm run: the run took longer than --max-seconds " << options.maxSeconds << "\n";
            done = true;
            exitCode = app::kExitFailure;
        }
        if (std::chrono::steady_clock::now() - lastScan > std::chrono::milliseconds(500)) {
            lastScan = std::chrono::steady_clock::now();
            supervisor.scanSharedMemory();
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    // World first: it tells the agents the run is over, so they leave DDS cleanly.
    supervisor.signal(world, SIGTERM);
    supervisor.stopAll(kStopGraceMs);
    if (const Supervisor::Child& w = supervisor.children()[static_cast<std::size_t>(world)]; w.status != 0) {
        const std::string why = lastErrorLine(logDir / "world.log");
        std::cerr << "swarm run: the world ended with status " << w.status << ": "
                  << (why.empty() ? "see " + (logDir / "world.log").string() : why) << "\n";
        exitCode = app::kExitFailure;
    }
    // Also after UDP runs: the discovery server uses shared memory of its own.
    for (int d = network.domain; d < network.domain + domainsSpanned; ++d) {
        supervisor.removeSharedMemory(d);
    }
    if (options.secure && !options.keepKeys) {
        fs::remove_all(keysDir, ec);
    }
    if (options.netns && lab.tearDown() != 0) {
        std::cerr << "swarm run: some network namespaces could not be deleted (ip netns list)\n";
        exitCode = app::kExitFailure;
    }
    std::printf("swarm run: %s; run directory %s\n", exitCode == app::kExitOk ? "done" : "stopped",
                runDir.string().c_str());
    return exitCode;
}

}  // namespace swarm::launch
