#include "swarm/world/world_app.hpp"

#include "swarm/app/session_clock.hpp"
#include "swarm/world/world_dds_ports.hpp"
#include "swarm/world/world_session.hpp"

namespace swarm::world {

int WorldApp::run() {
    app::WallClock clock;
    return runWorldSession(options_, ddsWorldPorts, clock);
}

}  // namespace swarm::world
