#pragma once
/// Kernel-level impairment of the packets one agent host receives from the other agent hosts: the
/// iptables rules, the tools that install them, and `swarm impair`, which puts them in the network
/// namespace it runs in (a container's) around one command. `swarm run --netns` installs the same
/// rules in each agent's namespace (docs/network.md).

#include <cstdint>
#include <string>
#include <vector>

#include "swarm/record/run_record.hpp"

namespace swarm::cli {

/// The NFQUEUE number that delayed packets go to; swarm-netdelay holds them there.
inline constexpr int kDelayQueue = 0;

/// iptables-restore input for the filter table: UDP from `agentSubnet` (CIDR) is dropped with the
/// configured probability, then (when delaying) queued for swarm-netdelay. The drop comes first, so a
/// lost packet is not also delayed; with no delayer running NFQUEUE drops, so a dead delayer shows.
std::string impairmentRules(const record::KernelImpairment& impairment, const std::string& agentSubnet);

/// swarm-netdelay's command line (from `binDir`) for this impairment, serving this network namespace;
/// append `--netns PATH...` to serve others instead.
std::vector<std::string> delayerCommand(const std::string& binDir, const record::KernelImpairment& impairment,
                                        std::uint64_t seed);

struct ToolResult {
    int status = -1;
    std::string output;  ///< stdout and stderr together
};

/// Runs a tool found on PATH with `input` on its stdin and waits for it; never throws.
ToolResult runTool(const std::vector<std::string>& argv, const std::string& input = "");

/// argv as one line, for messages.
std::string commandLine(const std::vector<std::string>& argv);

struct ImpairOptions {
    record::KernelImpairment impairment;
    std::string agentSubnet;           ///< CIDR of the other agents' addresses
    std::uint64_t seed = 1;            ///< of the delays
    std::vector<std::string> command;  ///< what runs while the rules are in place
};
/// `swarm impair`: installs the rules in this network namespace, starts swarm-netdelay when delaying,
/// runs the command and returns its exit code. A stop signal goes on to the command; if the delayer dies,
/// the command is stopped and the result is a failure.
int runImpair(const ImpairOptions& options);

}  // namespace swarm::cli
