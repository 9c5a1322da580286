#pragma once
/// What `swarm run` starts, decided before anything starts: the flags a run refuses together, the
/// participant ids of every process, and the command line of each (world, monitor, agents, discovery
/// server, delayer). Pure: it reads no file and starts nothing, so every argv is unit-tested.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "swarm/config/scenario.hpp"
#include "swarm/core/result.hpp"
#include "swarm/launch/network_choice.hpp"
#include "swarm/launch/run_options.hpp"

namespace swarm::launch {

/// A monitor or world that keeps dying is not helped by more restarts.
inline constexpr int kMaxRestarts = 3;
/// Secured participants that discover several others at once lost handshakes in Fast DDS 2.9.1
/// (docs/security.md): agents of a secured run start one at a time, this far apart...
inline constexpr int kSecureAgentStaggerMs = 300;
/// ... and an agent that has not heard the world this long after joining joins again.
inline constexpr int kSecureRejoinAfterSeconds = 8;
/// Agents run at a lower CPU priority than the world, the monitor and the discovery server: those few
/// processes serve every agent, and when hundreds of agents share two cores a fair share starved them
/// (at 200 agents the world's sockets dropped 95 000 datagrams while the agents assembled; docs/dds.md).
inline constexpr int kAgentNiceness = 10;
inline constexpr const char* kDiscoveryServerBinary = "/usr/bin/fast-discovery-server";

/// Why `options` cannot run `spec` (flags that do not go together, more agents than one host runs), as the
/// message for the user; the network the run will use otherwise. Whether network namespaces can be made
/// here is the caller's to ask (netlab::NetnsLab::unavailableReason).
core::Result<NetworkChoice> checkRun(const RunOptions& options, const config::ScenarioSpec& spec);

/// Every process gets an explicit participant id: world 0, monitor 1, agent process i: i + 2, after them one
/// for each restart of the monitor and of the world, then a spare for each agent. A restarted process does
/// not take the ports of the dead one, which the others still know until its lease ends; ids past
/// dds::kParticipantIdsPerDomain use the next domain's ports, so a run holds as many domains as it spans.
struct ParticipantIds {
    int agents = 0;  ///< agent processes

    static int world() { return 0; }
    static int monitor() { return 1; }
    static int agent(int i) { return i + 2; }
    /// The monitor (world) started for the n-th time after its first, n >= 1.
    int restartedMonitor(int n) const { return agents + 2 + (n - 1); }
    int restartedWorld(int n) const { return agents + 2 + kMaxRestarts + (n - 1); }
    /// The id agent i takes when it joins again as a new participant (docs/security.md).
    int spareAgent(int i) const { return agents + 2 + 2 * kMaxRestarts + i; }
    int count() const { return agents + 2 + 2 * kMaxRestarts + agents; }
    int domainsSpanned() const;
};

/// Where a process runs: its network namespace (empty: this one) and the one address Fast DDS may use.
struct Host {
    std::string netnsPath;
    std::string address = "127.0.0.1";
};

/// One process to start, as Supervisor::start takes it.
struct ProcessSpec {
    std::string name;
    std::vector<std::string> argv;
    std::string logFile;  ///< empty: the launcher's own output
    std::string netnsPath;
    int niceness = 0;
};

/// What the command lines depend on beyond the user's options, known once the domain is locked, the run
/// directory made and the hosts placed.
struct RunPlacement {
    std::string binDir;        ///< where swarm-world, swarm-agent, swarm-monitor and swarm-netdelay are
    std::string scenarioPath;  ///< absolute
    std::string runDir;        ///< absolute; logs in runDir/logs
    dds::NetworkOptions network;
    NetworkChoice choice;
    std::optional<std::string> discoveryServer;  ///< ADDRESS:PORT, when the run has one
    std::optional<std::string> keysDir;          ///< a secured run's keys
    record::KernelImpairment kernel;             ///< with netemInKernel as found (netns runs)
    Host worldHost;
    Host monitorHost;
    std::vector<Host> agentHosts;  ///< one per agent process, or empty: every agent on this host
};

class ProcessPlan {
  public:
    ProcessPlan(const RunOptions& options, const config::ScenarioSpec& spec, RunPlacement placement);

    /// The world; `restarts` > 0: its restarted instance of that number, which resumes the run.
    ProcessSpec world(int restarts = 0) const;
    /// The monitor (its progress lines on the launcher's output); restarted, it continues the record.
    ProcessSpec monitor(int restarts = 0) const;
    /// Agent process `i` (of ids().agents), with the robots robotsOf(i).
    ProcessSpec agent(int i) const;
    const std::vector<std::uint32_t>& robotsOf(int i) const {
        return groups_.at(static_cast<std::size_t>(i));
    }
    /// A Fast DDS Discovery Server on the world's host at `port`, for the whole run.
    ProcessSpec discoveryServer(int port) const;
    /// swarm-netdelay serving the agents' namespaces, when the run delays packets in the kernel.
    std::optional<ProcessSpec> delayer(const std::vector<std::string>& agentNetnsPaths) const;

    const ParticipantIds& ids() const { return ids_; }
    const RunPlacement& placement() const { return placement_; }
    std::string logPath(const std::string& process) const;

  private:
    /// argv[0] then the flags every process of the run shares, then the rest of `argv`.
    std::vector<std::string> withCommonFlags(std::vector<std::string> argv, const Host& host) const;

    RunOptions options_;
    config::ScenarioSpec spec_;
    RunPlacement placement_;
    std::vector<std::vector<std::uint32_t>> groups_;  ///< the robots of each agent process
    ParticipantIds ids_;
};

/// The robots of each agent process: robot i alone in process i, or with --robots-per-process K, groups of
/// K robots that start near each other (schedule::groupsByStart).
std::vector<std::vector<std::uint32_t>> robotsByProcess(const config::ScenarioSpec& spec,
                                                        int robotsPerProcess);

}  // namespace swarm::launch
