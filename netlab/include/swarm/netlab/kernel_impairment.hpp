#pragma once
/// Kernel-level impairment of the packets one agent host receives from the other agent hosts: the
/// iptables rules and the delayer that serves them. `swarm impair` (launch/impair.hpp) puts them in the
/// network namespace it runs in (a container's) around one command; `swarm run --netns` installs the same
/// rules in each agent's namespace (docs/network.md).

#include <cstdint>
#include <string>
#include <vector>

#include "swarm/core/result.hpp"
#include "swarm/record/run_record.hpp"

namespace swarm::netlab {

/// The NFQUEUE number that delayed packets go to; swarm-netdelay holds them there.
inline constexpr int kDelayQueue = 0;

/// Which received packets come from another agent host: those from `subnet` (CIDR) where the addresses
/// are planned (`swarm run --netns`, docker/compose.yml); with no subnet, those carrying the DSCP mark
/// kAgentDscp, which every agent host then puts on the UDP it sends (a Docker Swarm stack or any
/// orchestrator that hands out the addresses itself: docs/orchestrators.md).
struct AgentSource {
    std::string subnet;
    bool byMark() const { return subnet.empty(); }
};

/// The DSCP codepoint of agent traffic (6 bits; 0x0b is unassigned, so nothing else on a host sets it).
inline constexpr int kAgentDscp = 0x0b;

/// iptables-restore input: UDP from `source` is dropped with the configured probability, then (when
/// delaying) queued for swarm-netdelay, in the filter table's chain of our own. The drop comes first, so a
/// lost packet is not also delayed; with no delayer running NFQUEUE drops, so a dead delayer shows. By
/// mark, the mangle table also marks the UDP this host sends, and loopback is left alone both ways.
std::string impairmentRules(const record::KernelImpairment& impairment, const AgentSource& source);

/// swarm-netdelay's command line (from `binDir`) for this impairment, serving this network namespace;
/// append `--netns PATH...` to serve others instead.
std::vector<std::string> delayerCommand(const std::string& binDir, const record::KernelImpairment& impairment,
                                        std::uint64_t seed);

/// Puts the rules in this network namespace (replacing ours left by a run that was killed); fails with
/// iptables-restore's complaint and its input.
core::Status installImpairment(const record::KernelImpairment& impairment, const AgentSource& source);
/// Removes our rules from this network namespace, if any.
void removeImpairment();

}  // namespace swarm::netlab
