#pragma once
/// What a user asks of `swarm run`: the scenario, the network, the run directory and the run's limits.
/// The launcher's parts (the process plan, the network choice) read it; runSwarm (run_swarm.hpp) acts on it.

#include <optional>
#include <string>

#include "swarm/config/scenario.hpp"
#include "swarm/dds/node.hpp"
#include "swarm/record/run_record.hpp"

namespace swarm::launch {

/// Most agent processes one `swarm run` starts; with robots sharing processes (--robots-per-process) the
/// run's robots may be as many as `swarm sim` takes.
inline constexpr int kMaxRunAgents = 1000;

struct RunOptions {
    std::string scenario;
    config::Overrides overrides;
    std::optional<int> domain;                ///< default: a free one
    dds::NetworkOptions network;              ///< the domain and transport are set by the run
    std::optional<dds::Transport> transport;  ///< unset: chosen by the swarm's size (network_choice.hpp)
    bool discoveryServer = false;             ///< start a Fast DDS Discovery Server for the run
    bool mailboxes = false;  ///< UDP with the agents' shared-memory mailboxes (docs/dds.md, "Mailboxes")
    std::optional<std::string> outDir;
    double maxSeconds = 600;
    std::optional<double> joinTimeoutSeconds;  ///< the world's; default 20 s + 0.1 s per agent
    bool quiet = false;
    /// Every process in its own network namespace on one bridge, UDP only, with `kernel` impairment
    /// between agent hosts (docs/network.md).
    bool netns = false;
    record::KernelImpairment kernel;
    std::optional<int> webPort;  ///< the monitor serves the live dashboard on 127.0.0.1:webPort
    bool secure = false;         ///< DDS Security with keys made for the run (docs/security.md)
    bool keepKeys = false;       ///< leave RUN_DIR/keys after the run
    /// Robots in each agent process (docs/design-shared-processes.md); 1: one process per robot.
    int robotsPerProcess = 1;
};

/// The agent processes a run of `robots` robots starts, `robotsPerProcess` robots to each.
inline int agentProcessCount(int robots, int robotsPerProcess) {
    return (robots + robotsPerProcess - 1) / robotsPerProcess;
}

}  // namespace swarm::launch
