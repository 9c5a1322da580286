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
    /// Reads the world's tiles and writes the deposits; fails with the message of the endpoint that could
    /// not be made.
    static core::Result<PheromoneLink> open(dds::Node& node, eprosima::fastdds::dds::Subscriber* subscriber,
                                            eprosima::fastdds::dds::Publisher* publisher,
                                            const core::AreaGrid& area) {
        dds::EndpointBatch made;
        auto* tiles = made(node.readerOn<msg::PheromoneTilePubSubType>(subscriber, dds::kPheromoneTileTopic,
                                                                       dds::kStateReaderProfile));
        auto* deposits = made(node.writerOn<msg::PheromoneDepositPubSubType>(
            publisher, dds::kPheromoneDepositTopic, dds::kEventWriterProfile));
        if (!made.status()) {
            return core::Error{made.status().error()};
        }
        return PheromoneLink(area, tiles, deposits);
    }

    /// Takes the tiles that came, from the run's world only.
    void take(dds::StateIntake& state) {
        state.takePheromone(dds::takeHeard<msg::PheromoneTile>(tiles_), copy_);
    }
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
    PheromoneLink(const core::AreaGrid& area, eprosima::fastdds::dds::DataReader* tiles,
                  eprosima::fastdds::dds::DataWriter* deposits)
        : copy_(area), tiles_(tiles), deposits_(deposits) {}

    dds::PheromoneAssembler copy_;
    eprosima::fastdds::dds::DataReader* tiles_;
    eprosima::fastdds::dds::DataWriter* deposits_;
};

}  // namespace swarm::agent
