#pragma once
/// `swarm run`: a distributed run on this host. World, monitor and one agent per robot as separate
/// processes talking Fast DDS on the run's own domain; the launcher only starts, watches and stops them.

#include "swarm/launch/run_options.hpp"

namespace swarm::launch {

/// `swarm run`: world, monitor and the agent processes (one per robot, or per --robots-per-process), started,
/// watched and stopped; returns the exit code (app::ExitCode).
int runSwarm(const RunOptions& options);

}  // namespace swarm::launch
