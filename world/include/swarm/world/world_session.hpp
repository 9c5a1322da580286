#pragma once
/// One world's life, behind its ports and its clock: load the scenario (and the state of a run to resume),
/// make the ports, announce the run, answer joins, start the clock once the swarm has assembled, run the
/// area and failure schedule to the tick limit, and say STOPPED. swarm-world runs it on DDS and the wall
/// clock (WorldApp); a unit test on ports and a clock of its own.

#include "swarm/app/session_clock.hpp"
#include "swarm/world/world_options.hpp"
#include "swarm/world/world_ports.hpp"

namespace swarm::world {

/// The exit code: 0 after a normal end, 1 when the ports cannot be made or the swarm did not assemble in
/// time, 2 on a bad scenario (nothing made).
int runWorldSession(const WorldOptions& options, const WorldPortsMaker& makePorts, app::SessionClock& clock);

}  // namespace swarm::world
