#pragma once
/// The scenario as every process of a distributed run runs it: the world's text and its command line's
/// choices, carried by the run control.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "swarm/config/scenario.hpp"
#include "swarm/core/result.hpp"
#include "swarm_msgs.h"

namespace swarm::app {

/// The scenario a run control announces: its text parsed (the map comes over DDS, not from a file), with the
/// world's agents, seed, coverage radius, tick limit, link model and controller. Fails on a text that does
/// not parse.
core::Result<config::ScenarioSpec> scenarioOfRun(const msg::RunControl& control);

/// --controller NAME: the robots run NAME (with its defaults unless the scenario chose it and set them).
/// CLI11 refuses another name with the allowed ones (exit 2).
void addControllerFlag(CLI::App& cli, std::optional<std::string>& controller);

}  // namespace swarm::app
