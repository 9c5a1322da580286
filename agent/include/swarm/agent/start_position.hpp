#pragma once
/// Where a robot starts. Pure.

#include <cstdint>
#include <vector>

#include "swarm/config/scenario.hpp"

namespace swarm::agent {

/// Robot `id`'s starting point: the world's placement for ids within the scenario's count (the positions the
/// simulator uses), a random inside point from the robot's own stream for an id beyond it (a robot that
/// joined a run that takes as many as join).
core::Vec2 startPosition(const config::ScenarioSpec& spec, std::uint32_t id);
/// The start of every robot within the scenario's count, by id: where the world places them.
std::vector<core::Vec2> startPositions(const config::ScenarioSpec& spec);

}  // namespace swarm::agent
