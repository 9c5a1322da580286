#include "swarm/agent/agent_app.hpp"

#include "swarm/agent/agent_dds_ports.hpp"
#include "swarm/agent/agent_session.hpp"
#include "swarm/app/session_clock.hpp"

namespace swarm::agent {

int AgentApp::run() {
    app::WallClock clock;
    return runAgentSession(options_, ddsAgentPorts, clock);
}

}  // namespace swarm::agent
