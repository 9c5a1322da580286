#include "swarm/launch/process_plan.hpp"

#include <filesystem>

#include "swarm/app/impairment_flags.hpp"
#include "swarm/core/limits.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/dds_process/join_timeout.hpp"
#include "swarm/netlab/kernel_impairment.hpp"
#include "swarm/schedule/process_groups.hpp"
#include "swarm/schedule/schedule.hpp"

namespace swarm::launch {

namespace fs = std::filesystem;

core::Result<NetworkChoice> checkRun(const RunOptions& options, const config::ScenarioSpec& spec) {
    const int processes = agentProcessCount(spec.agents, options.robotsPerProcess);
    if (processes > kMaxRunAgents) {
        return core::Error{"agents: " + std::to_string(spec.agents) + " robots " +
                           (options.robotsPerProcess > 1
                                ? "in groups of " + std::to_string(options.robotsPerProcess) + " need "
                                : "need ") +
                           std::to_string(processes) + " agent processes, more than the " +
                           std::to_string(kMaxRunAgents) +
                           " swarm run starts on one host (--agents N to run fewer, --robots-per-process K "
                           "to put K robots in each process; swarm sim simulates up to " +
                           std::to_string(core::kMaxAgents) + " robots)"};
    }
    if (options.robotsPerProcess > 1 && options.netns) {
        // One namespace per process would put K robots on one host: not what a netns run's loss between
        // hosts is for.
        return core::Error{
            "--robots-per-process does not go with --netns: each robot there is a host of its own"};
    }
    if (options.netns && options.transport == dds::Transport::Shm) {
        return core::Error{"--netns needs --transport udp: shared memory would bypass the kernel's network"};
    }
    if (options.netns && options.discoveryServer) {
        // Tried: with the server in the world's namespace no client ever matched (0 of 31 joined in
        // 60 s); simple discovery over the bridge's multicast works (docs/network.md).
        return core::Error{
            "--netns does not work with --discovery-server yet: leave it out (simple discovery runs over the "
            "bridge)"};
    }
    if (options.netns && options.webPort) {
        // The monitor's namespace is not reachable from this host's browser.
        return core::Error{
            "--netns does not work with --web yet: the monitor runs in a namespace of its own"};
    }
    if (options.mailboxes && options.netns) {
        return core::Error{
            "--mailboxes does not go with --netns: shared memory would bypass the kernel's "
            "network between the agent hosts"};
    }
    if (options.mailboxes && options.transport == dds::Transport::Shm) {
        return core::Error{"--mailboxes carry UDP's user data: leave --transport out, or give udp"};
    }
    if (options.discoveryServer && options.transport == dds::Transport::Shm) {
        return core::Error{"--discovery-server needs --transport udp (the server is reached over UDP)"};
    }
    if (options.secure && options.transport == dds::Transport::Shm) {
        // Measured at 12 agents: in 3 of 8 secured runs on shared memory two agents never completed the
        // handshake with the world (no error from Fast DDS), where 8 of 8 over UDP did (docs/security.md).
        return core::Error{
            "--secure runs over UDP: with shared memory, Fast DDS 2.9.1 lost the authentication of some "
            "agents "
            "(leave --transport out, or give udp)"};
    }
    // Secured runs are UDP with simple discovery (docs/security.md), whatever the swarm's size.
    const NetworkChoice choice =
        chooseNetwork(processes, options.secure ? std::optional(dds::Transport::Udp) : options.transport,
                      options.discoveryServer, options.netns, options.mailboxes);
    if (options.secure && choice.discoveryServer) {
        // The server would need a certificate of its own and fast-discovery-server a profile to load it.
        return core::Error{"--secure runs with simple discovery only, not with --discovery-server"};
    }
    return choice;
}

int ParticipantIds::domainsSpanned() const {
    return (count() + dds::kParticipantIdsPerDomain - 1) / dds::kParticipantIdsPerDomain;
}

std::vector<std::vector<std::uint32_t>> robotsByProcess(const config::ScenarioSpec& spec,
                                                        int robotsPerProcess) {
    if (robotsPerProcess <= 1) {
        std::vector<std::vector<std::uint32_t>> alone;
        for (int i = 0; i < spec.agents; ++i) {
            alone.push_back({static_cast<std::uint32_t>(i)});
        }
        return alone;
    }
    core::Rng worldRng(spec.seed, schedule::kWorldStream);
    return schedule::groupsByStart(schedule::initialPositions(spec, worldRng), robotsPerProcess);
}

ProcessPlan::ProcessPlan(const RunOptions& options, const config::ScenarioSpec& spec, RunPlacement placement)
    : options_(options),
      spec_(spec),
      placement_(std::move(placement)),
      groups_(robotsByProcess(spec, options.robotsPerProcess)),
      ids_{static_cast<int>(groups_.size())} {}

std::string ProcessPlan::logPath(const std::string& process) const {
    return (fs::path(placement_.runDir) / "logs" / (process + ".log")).string();
}

std::vector<std::string> ProcessPlan::withCommonFlags(std::vector<std::string> argv, const Host& host) const {
    const dds::NetworkOptions& network = placement_.network;
    std::vector<std::string> common = {"--interface",   host.address,
                                       "--domain",      std::to_string(network.domain),
                                       "--transport",   dds::transportName(network.transport),
                                       "--qos",         network.qosFile,
                                       "--max-seconds", std::to_string(options_.maxSeconds + 30)};
    if (placement_.discoveryServer) {
        common.insert(common.end(), {"--discovery-server", *placement_.discoveryServer});
    }
    if (placement_.keysDir) {
        common.insert(common.end(), {"--security-dir", *placement_.keysDir});
    }
    if (network.runId) {
        common.insert(common.end(), {"--run-id", *network.runId});
    }
    if (network.mailboxes != dds::Mailboxes::None) {
        common.push_back("--mailboxes");
    }
    argv.insert(argv.begin() + 1, common.begin(), common.end());
    return argv;
}

ProcessSpec ProcessPlan::world(int restarts) const {
    std::vector<std::string> argv = {placement_.binDir + "/swarm-world",
                                     placement_.scenarioPath,
                                     "--agents",
                                     std::to_string(spec_.agents),
                                     "--seed",
                                     std::to_string(spec_.seed),
                                     "--max-ticks",
                                     std::to_string(spec_.maxTicks),
                                     "--state",
                                     (fs::path(placement_.runDir) / "logs" / "world.state").string(),
                                     "--await-monitor"};
    if (options_.joinTimeoutSeconds) {
        argv.insert(argv.end(), {"--join-timeout", std::to_string(*options_.joinTimeoutSeconds)});
    } else if (options_.secure) {
        // The world's default, plus the staggered start and two agents' worth of joining again.
        const double seconds = app::defaultJoinTimeoutSeconds(spec_.agents) +
                               spec_.agents * kSecureAgentStaggerMs / 1000.0 +
                               2.0 * kSecureRejoinAfterSeconds;
        argv.insert(argv.end(), {"--join-timeout", std::to_string(seconds)});
    }
    if (options_.overrides.controller) {
        argv.insert(argv.end(), {"--controller", *options_.overrides.controller});
    }
    // The world publishes the link model (with these overrides) to every agent in the run control.
    for (const std::string& a : app::linkArguments(
             options_.overrides.lossProbability, options_.overrides.latencyMs, options_.overrides.jitterMs)) {
        argv.push_back(a);
    }
    const int id = restarts == 0 ? ParticipantIds::world() : ids_.restartedWorld(restarts);
    argv.insert(argv.end(), {"--participant-id", std::to_string(id)});
    return {"world", withCommonFlags(argv, placement_.worldHost), logPath("world"),
            placement_.worldHost.netnsPath};
}

ProcessSpec ProcessPlan::monitor(int restarts) const {
    std::vector<std::string> argv = {placement_.binDir + "/swarm-monitor", "--out", placement_.runDir,
                                     "--dds-chosen-by", placement_.choice.automatic ? "auto" : "flags"};
    if (options_.quiet) {
        argv.push_back("--quiet");
    }
    if (options_.webPort) {
        argv.insert(argv.end(), {"--web", std::to_string(*options_.webPort)});
    }
    if (options_.netns) {
        for (const std::string& a : app::kernelImpairmentArguments(placement_.kernel)) {
            argv.push_back(a);
        }
        if (placement_.kernel.netemInKernel) {
            argv.push_back("--kernel-netem");
        }
    }
    const int id = restarts == 0 ? ParticipantIds::monitor() : ids_.restartedMonitor(restarts);
    argv.insert(argv.end(), {"--participant-id", std::to_string(id)});
    if (restarts > 0) {
        argv.push_back("--resume");  // it continues the record (docs/dds.md)
    }
    return {"monitor", withCommonFlags(argv, placement_.monitorHost), "", placement_.monitorHost.netnsPath};
}

ProcessSpec ProcessPlan::agent(int i) const {
    const std::string name = "agent-" + std::to_string(i);
    std::string robots;
    for (const std::uint32_t id : robotsOf(i)) {
        robots += (robots.empty() ? "" : ",") + std::to_string(id);
    }
    std::vector<std::string> argv = {placement_.binDir + "/swarm-agent",
                                     "--id",
                                     robots,
                                     "--participant-id",
                                     std::to_string(ParticipantIds::agent(i)),
                                     "--spare-participant-id",
                                     std::to_string(ids_.spareAgent(i)),
                                     "--body-dir",
                                     (fs::path(placement_.runDir) / "logs").string()};
    if (placement_.keysDir) {
        argv.insert(argv.end(), {"--security-identity", name});  // the process's, whatever robots it runs
    }
    if (options_.secure) {
        argv.insert(argv.end(), {"--rejoin-after", std::to_string(kSecureRejoinAfterSeconds)});
    }
    const Host host =
        placement_.agentHosts.empty() ? Host{} : placement_.agentHosts.at(static_cast<std::size_t>(i));
    return {name, withCommonFlags(argv, host), logPath(name), host.netnsPath, kAgentNiceness};
}

ProcessSpec ProcessPlan::discoveryServer(int port) const {
    const Host& host = placement_.worldHost;
    return {"discovery-server",
            {kDiscoveryServerBinary, "-i", "0", "-l", host.address, "-p", std::to_string(port), "-x",
             std::string(dds::kDiscoveryServerProfile) + "@" + placement_.network.qosFile},
            logPath("discovery-server"),
            host.netnsPath};
}

std::optional<ProcessSpec> ProcessPlan::delayer(const std::vector<std::string>& agentNetnsPaths) const {
    if (!options_.netns || !placement_.kernel.delays()) {
        return std::nullopt;
    }
    std::vector<std::string> argv = netlab::delayerCommand(placement_.binDir, placement_.kernel, spec_.seed);
    argv.insert(argv.end(), {"--max-seconds", std::to_string(options_.maxSeconds + 30), "--netns"});
    argv.insert(argv.end(), agentNetnsPaths.begin(), agentNetnsPaths.end());
    return ProcessSpec{"netdelay", argv, logPath("netdelay"), ""};
}

}  // namespace swarm::launch
