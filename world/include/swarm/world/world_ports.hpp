#pragma once
/// What a world session hears and says, as the run's messages: nothing of DDS. world_dds_ports.hpp puts
/// them on the run's topics; a unit test hands the session ports of its own.

#include <functional>
#include <memory>
#include <vector>

#include "swarm/core/result.hpp"
#include "swarm/dds/heard.hpp"
#include "swarm/dds/node.hpp"  // NetworkOptions
#include "swarm/dds/sample_check.hpp"
#include "swarm_msgs.h"

namespace swarm::world {

using HeardJoin = dds::Heard<msg::JoinRequest>;
using HeardDeposit = dds::Heard<msg::PheromoneDeposit>;

class WorldPorts {
  public:
    virtual ~WorldPorts() = default;
    /// The run control, the area's tiles and the ids' assignments: the state every process of the run is
    /// to have, also one that comes late.
    virtual void sendControl(const msg::RunControl& control) = 0;
    virtual void sendTile(const msg::AreaTile& tile) = 0;
    virtual void sendAssignment(const msg::Assignment& assignment) = 0;
    /// A BAPS run's shared pheromone field, tile by tile.
    virtual void sendPheromoneTile(const msg::PheromoneTile& tile) = 0;
    /// What came since the last call, oldest first.
    virtual std::vector<HeardJoin> takeJoins() = 0;
    virtual std::vector<HeardDeposit> takeDeposits() = 0;
    /// The participants on the domain now: a robot whose holder has left is free to join as again.
    virtual const dds::Presence& presence() const = 0;
};

/// Makes a world's ports on `network`, the pheromone field's with them when `pheromone`; fails with the
/// reason.
using WorldPortsMaker = std::function<core::Result<std::unique_ptr<WorldPorts>>(
    const dds::NetworkOptions& network, bool pheromone)>;

}  // namespace swarm::world
