#pragma once
/// The command-line flags that put a process on the run's DDS network, shared by swarm-world,
/// swarm-agent, swarm-monitor and `swarm run` so that they read the same way everywhere.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <string>

#include "swarm/app/command_line.hpp"
#include "swarm/dds/node.hpp"

namespace swarm::app {

/// --transport's values by their names (dds::transportName), refused as "TEXT is not a transport (shm or
/// udp)" (CLI11's CheckedTransformer said "Check TEXT value in {shm->0,udp->1} OR {0,1} FAILED").
inline CLI::Validator transportByName() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            for (const dds::Transport t : {dds::Transport::Shm, dds::Transport::Udp}) {
                if (text == dds::transportName(t)) {
                    text = std::to_string(static_cast<int>(t));
                    return {};
                }
            }
            return text + " is not a transport (shm or udp)";
        },
        "shm or udp", "");
}

inline void addNetworkFlags(CLI::App& cli, dds::NetworkOptions& network) {
    network.qosFile = SWARM_DEFAULT_QOS_FILE;
    cli.add_option("--domain", network.domain, "DDS domain id of the run")
        ->check(CLI::Range(0, dds::kMaxDomainId));
    cli.add_option("--transport", network.transport, "Data transport: shm (one host) or udp")
        ->transform(transportByName());
    // One value per flag, repeated for more: a list flag would take the scenario after it as one more.
    cli.add_option(
           "--discovery-server", network.discoveryServers,
           "Use the Discovery Server at HOST:PORT (IPv4 or a DNS name); repeat the flag for more, the "
           "i-th given being server id i")
        ->allow_extra_args(false);
    cli.add_flag_callback(
        "--mailboxes", [&network] { network.mailboxes = dds::Mailboxes::Post; },
        "UDP: send to this host's agents through their shared-memory mailboxes, which each agent empties "
        "once "
        "a tick (docs/dds.md); one --interface; not with kernel impairment, which they bypass");
    cli.add_option("--interface", network.interfaces,
                   "UDP: interface address(es) to use (default 127.0.0.1)");
    cli.add_option("--qos", network.qosFile, "Fast DDS XML QoS profiles")->check(CLI::ExistingFile);
    cli.add_option("--participant-id", network.participantId, "RTPS participant id (default: automatic)")
        ->check(CLI::Range(0, 10000));
    cli.add_option("--security-dir", network.securityDir,
                   "DDS Security: the run's keys (swarm run --secure or swarm keys makes them); "
                   "authenticate by this process's name")
        ->check(CLI::ExistingDirectory);
    // The run id is written into state files as one word.
    cli.add_option("--run-id", network.runId,
                   "The run this process belongs to (letters, digits and ._:-): only its world is believed "
                   "(swarm run gives every process its run's)")
        ->check([](const std::string& id) {
            const bool plain =
                !id.empty() && id.size() <= 100 && std::all_of(id.begin(), id.end(), [](char c) {
                    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == ':' ||
                           c == '-';
                });
            return plain ? std::string() : "a run id is 1 to 100 letters, digits and . _ : -";
        });
    cli.add_option("--security-identity", network.securityIdentity,
                   "DDS Security: authenticate as this identity of --security-dir instead (world, monitor, "
                   "agent, agent-N)")
        ->needs("--security-dir");
}

}  // namespace swarm::app

namespace swarm::app {}  // namespace swarm::app
