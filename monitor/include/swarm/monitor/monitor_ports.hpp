#pragma once
/// What a monitor session hears, as the run's messages: nothing of DDS. monitor_dds_ports.hpp takes them
/// from the run's topics; a unit test hands the session ports of its own.

#include <functional>
#include <memory>
#include <vector>

#include "swarm/core/result.hpp"
#include "swarm/dds/heard.hpp"
#include "swarm/dds/node.hpp"  // NetworkOptions
#include "swarm/dds/sample_check.hpp"
#include "swarm_msgs.h"

namespace swarm::monitor {

class MonitorPorts {
  public:
    virtual ~MonitorPorts() = default;
    /// What came since the last call, oldest first: the world's state, every robot's beacon, the agents'
    /// telemetry.
    virtual dds::HeardState takeState() = 0;
    virtual std::vector<dds::Heard<msg::Beacon>> takeBeacons() = 0;
    virtual std::vector<dds::Heard<msg::Telemetry>> takeTelemetry() = 0;
    /// The participants on the domain now: who the run's world is, and whether it is still here.
    virtual const dds::Presence& presence() const = 0;
};

/// Makes a monitor's ports on `network` (again, with discovery servers, for robots not heard since a cut:
/// then beside the ports in use, which go once the new ones exist); fails with the reason.
using MonitorPortsMaker =
    std::function<core::Result<std::unique_ptr<MonitorPorts>>(const dds::NetworkOptions& network)>;

}  // namespace swarm::monitor
