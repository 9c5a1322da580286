#pragma once
/// One monitor's life, behind its ports and its clock: resume a dead monitor's record if asked, hear the
/// world's state, every beacon and the agents' telemetry, judge liveness and convergence once a run tick,
/// write the run directory as the run goes and its summary at the end. swarm-monitor runs it on DDS and the
/// wall clock (MonitorApp); a unit test on ports and a clock of its own.

#include "swarm/app/session_clock.hpp"
#include "swarm/monitor/monitor_options.hpp"
#include "swarm/monitor/monitor_ports.hpp"

namespace swarm::monitor {

/// The exit code, as MonitorApp::run documents it.
int runMonitorSession(const MonitorOptions& options, const MonitorPortsMaker& makePorts,
                      app::SessionClock& clock);

}  // namespace swarm::monitor
