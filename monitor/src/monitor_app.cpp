#include "swarm/monitor/monitor_app.hpp"

#include "swarm/app/session_clock.hpp"
#include "swarm/monitor/monitor_dds_ports.hpp"
#include "swarm/monitor/monitor_session.hpp"

namespace swarm::monitor {

int MonitorApp::run() {
    app::WallClock clock;
    return runMonitorSession(options_, ddsMonitorPorts, clock);
}

}  // namespace swarm::monitor
