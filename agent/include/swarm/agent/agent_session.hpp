#pragma once
/// One agent process's life, behind its ports and its clock: take the spare participant id if its robots'
/// last process died with the primary one, join (again as a new participant when --rejoin-after says so),
/// take the robots, beacon until tick 0, then tick until the run stops. swarm-agent runs it on DDS and the
/// wall clock (AgentApp); a unit test on ports and a clock of its own.

#include "swarm/agent/agent_options.hpp"
#include "swarm/agent/agent_ports.hpp"
#include "swarm/app/session_clock.hpp"

namespace swarm::agent {

/// The exit code, as AgentApp::run documents it.
int runAgentSession(AgentOptions options, const AgentPortsMaker& makePorts, app::SessionClock& clock);

}  // namespace swarm::agent
