#pragma once
/// The command-line flags that put a process on the run's DDS network, shared by swarm-world,
/// swarm-agent, swarm-monitor and `swarm run` so that they read the same way everywhere.

#include <CLI/CLI.hpp>

#include "swarm/dds/node.hpp"

namespace swarm::app {

inline void addNetworkFlags(CLI::App& cli, dds::NetworkOptions& network) {
    network.qosFile = SWARM_DEFAULT_QOS_FILE;
    cli.add_option("--domain", network.domain, "DDS domain id of the run")
        ->check(CLI::Range(0, dds::kMaxDomainId));
    cli.add_option("--transport", network.transport, "Data transport: shm (one host) or udp")
        ->transform(CLI::CheckedTransformer(std::map<std::string, dds::Transport>{
            {"shm", dds::Transport::Shm}, {"udp", dds::Transport::Udp}}));
    cli.add_option("--discovery-server", network.discoveryServer, "Use the Discovery Server at IP:PORT");
    cli.add_option("--interface", network.interfaces,
                   "UDP: interface address(es) to use (default 127.0.0.1)");
    cli.add_option("--qos", network.qosFile, "Fast DDS XML QoS profiles")->check(CLI::ExistingFile);
    cli.add_option("--participant-id", network.participantId, "RTPS participant id (default: automatic)")
        ->check(CLI::Range(0, 10000));
}

}  // namespace swarm::app
