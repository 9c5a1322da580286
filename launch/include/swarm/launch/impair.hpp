#pragma once
/// `swarm impair`: kernel-level loss and delay (netlab/kernel_impairment.hpp) in the network namespace it
/// runs in, around one command, e.g. an agent in a container (docker/compose.yml).

#include <cstdint>
#include <string>
#include <vector>

#include "swarm/netlab/kernel_impairment.hpp"
#include "swarm/record/run_record.hpp"

namespace swarm::launch {

struct ImpairOptions {
    record::KernelImpairment impairment;
    netlab::AgentSource from;          ///< which packets are the other agents'
    std::uint64_t seed = 1;            ///< of the delays
    std::vector<std::string> command;  ///< what runs while the rules are in place
};
/// Installs the rules, starts swarm-netdelay when delaying, runs the command and returns its exit code. A
/// stop signal goes on to the command; if the delayer dies, the command is stopped and the result is a
/// failure.
int runImpair(const ImpairOptions& options);

}  // namespace swarm::launch
