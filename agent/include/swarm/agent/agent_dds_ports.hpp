#pragma once
/// An agent's ports on the run's DDS topics: a participant with the readers of the world's state, the join,
/// telemetry and every-beacon writers, the robots' beacon writers and readers by cell (beacon_links.hpp) and
/// a BAPS run's pheromone endpoints.

#include <memory>

#include "swarm/agent/agent_ports.hpp"

namespace swarm::agent {

/// An AgentPortsMaker: the participant on `network`, named `name`, with its state readers and its join,
/// telemetry and every-beacon writers; fails with the message of what could not be made.
core::Result<std::unique_ptr<AgentPorts>> ddsAgentPorts(const dds::NetworkOptions& network,
                                                        const std::string& name);

}  // namespace swarm::agent
