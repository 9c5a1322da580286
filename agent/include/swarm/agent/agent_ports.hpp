#pragma once
/// What an agent's session hears and says through one participant, as the run's messages: nothing of DDS.
/// agent_dds_ports.hpp puts them on the run's topics; a unit test hands the session ports of its own. On
/// discovery servers the session may make a second participant's ports beside the first (ParticipantMove).

#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "swarm/core/area_grid.hpp"  // Vec2
#include "swarm/core/result.hpp"
#include "swarm/dds/heard.hpp"
#include "swarm/dds/node.hpp"  // NetworkOptions
#include "swarm/dds/sample_check.hpp"
#include "swarm_msgs.h"

namespace swarm::agent {

/// Whether the monitor, the only reader of the telemetry and of the every-beacon topic, matches each.
struct MonitorMatch {
    bool telemetry = false;
    bool beacons = false;
};

class AgentPorts {
  public:
    virtual ~AgentPorts() = default;

    /// The participant these ports are, and who is on the domain now.
    virtual dds::SenderKey key() const = 0;
    virtual const dds::Presence& presence() const = 0;

    /// The world's state that came since the last call, oldest first.
    virtual dds::HeardState takeState() = 0;
    /// Whether run control has come that takeState has not taken: the world hears these ports.
    virtual bool controlWaiting() const = 0;
    /// Returns once state has come, or after `timeoutNs`.
    virtual void waitForState(long long timeoutNs) = 0;
    virtual void sendJoin(const msg::JoinRequest& request) = 0;

    /// The beacon writers and readers of `robots` robots on beacon cells of `cellSize` (once the run is
    /// known), then kept where the robots stand by followRobots.
    virtual void openBeacons(double cellSize, std::size_t robots) = 0;
    virtual core::Status followRobots(std::span<const core::Vec2> positions, long long nowNs) = 0;
    /// Robot `slot`'s beacon, to its neighbours and to the monitor.
    virtual void sendBeacon(std::size_t slot, const msg::Beacon& beacon) = 0;
    /// Every beacon from the neighbours since the last call, once for all the process's robots.
    virtual std::vector<dds::Heard<msg::Beacon>> takeBeacons() = 0;
    /// With mailboxes, delivers what the neighbours sent since the last tick (no wake-up of its own).
    virtual void takeMailboxes() = 0;

    virtual void sendTelemetry(const msg::Telemetry& telemetry) = 0;
    virtual MonitorMatch monitorMatch() const = 0;
    /// The telemetry or the every-beacon writer, made again beside the one the monitor has not matched.
    virtual core::Status makeTelemetryWriterAgain() = 0;
    virtual core::Status makeEveryBeaconWriterAgain() = 0;

    /// BAPS's shared field: the world's tiles in, the robots' deposits out, once opened.
    virtual core::Status openPheromone() = 0;
    virtual std::vector<dds::Heard<msg::PheromoneTile>> takePheromoneTiles() = 0;
    virtual void sendDeposit(const msg::PheromoneDeposit& deposit) = 0;
};

/// Makes an agent's ports on `network` as the participant `name`; fails with the reason.
using AgentPortsMaker = std::function<core::Result<std::unique_ptr<AgentPorts>>(
    const dds::NetworkOptions& network, const std::string& name)>;

}  // namespace swarm::agent
