#pragma once
/// DDS wiring of a BAPS robot's side of the shared pheromone field (docs/controllers.md, "BAPS across
/// processes").

#include <cstdint>

#include "swarm/dds/node.hpp"
#include "swarm/dds/pheromone_tiles.hpp"
#include "swarm/dds/state_intake.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm_msgsPubSubTypes.h"

namespace swarm::agent {

/// A BAPS robot's side of the shared pheromone field (the world owns it): a copy of the world's field from
/// its tiles, which the controller reads, and the deposit reported after each move.
class PheromoneLink {
  public:
    PheromoneLink(dds::Node& node, eprosima::fastdds::dds::Subscriber* subscriber,
                  eprosima::fastdds::dds::Publisher* publisher, const core::AreaGrid& area)
        : copy_(area),
          tiles_(node.reader(subscriber, node.topic<msg::PheromoneTilePubSubType>(dds::kPheromoneTileTopic),
                             dds::kStateReaderProfile)),
          deposits_(node.writer(publisher,
                                node.topic<msg::PheromoneDepositPubSubType>(dds::kPheromoneDepositTopic),
                                dds::kEventWriterProfile)) {}

    bool ready() const { return tiles_ != nullptr && deposits_ != nullptr; }
    /// Takes the tiles that came, from the run's world only.
    void take(dds::StateIntake& state) { state.takePheromone(tiles_, copy_); }
    const core::PheromoneField& field() const { return copy_.field(); }
    /// Robot `self` laid its deposit of `tick` where it stands, `at`.
    void deposit(std::uint32_t self, long long tick, const core::Vec2& at) {
        msg::PheromoneDeposit d;
        d.agent_id(self);
        d.tick(static_cast<std::uint32_t>(tick));
        d.x(at.x());
        d.y(at.y());
        deposits_->write(&d);
    }

  private:
    dds::PheromoneAssembler copy_;
    eprosima::fastdds::dds::DataReader* tiles_;
    eprosima::fastdds::dds::DataWriter* deposits_;
};

}  // namespace swarm::agent
