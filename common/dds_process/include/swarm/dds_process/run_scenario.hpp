#pragma once
/// The scenario as every process of a distributed run runs it: the world's text and its command line's
/// choices, carried by the run control.

#include <string>

#include "swarm/config/scenario.hpp"
#include "swarm/core/result.hpp"
#include "swarm_msgs.h"

namespace swarm::app {

/// The scenario a run control announces: its text parsed (the map comes over DDS, not from a file), with the
/// world's agents, seed, coverage radius, tick limit, link model and controller. Fails on a text that does
/// not parse.
core::Result<config::ScenarioSpec> scenarioOfRun(const msg::RunControl& control);

}  // namespace swarm::app
