#pragma once
/// A world's ports on the run's DDS topics: its participant, the writers of the run's state and the readers
/// of the joins (and of a BAPS run's pheromone deposits).

#include <memory>

#include "swarm/world/world_ports.hpp"

namespace swarm::world {

/// A WorldPortsMaker: the participant on `network`, named "world", with its endpoints; fails with the
/// message of what could not be made.
core::Result<std::unique_ptr<WorldPorts>> ddsWorldPorts(const dds::NetworkOptions& network, bool pheromone);

}  // namespace swarm::world
