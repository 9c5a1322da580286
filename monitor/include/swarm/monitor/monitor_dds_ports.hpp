#pragma once
/// A monitor's ports on the run's DDS topics: its participant and the readers of the world's state, of
/// every robot's beacon and of the agents' telemetry.

#include <memory>

#include "swarm/monitor/monitor_ports.hpp"

namespace swarm::monitor {

/// A MonitorPortsMaker: the participant on `network`, named "monitor", with its readers; fails with the
/// message of what could not be made.
core::Result<std::unique_ptr<MonitorPorts>> ddsMonitorPorts(const dds::NetworkOptions& network);

}  // namespace swarm::monitor
