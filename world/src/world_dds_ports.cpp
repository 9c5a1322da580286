#include "swarm/world/world_dds_ports.hpp"

#include "swarm/dds/topics.hpp"
#include "swarm_msgsPubSubTypes.h"

namespace swarm::world {

namespace fdds = eprosima::fastdds::dds;

namespace {

class DdsWorldPorts final : public WorldPorts {
  public:
    static core::Result<std::unique_ptr<WorldPorts>> open(const dds::NetworkOptions& network,
                                                          bool pheromone) {
        auto created = dds::Node::create(network, "world");
        if (!created) {
            return core::Error{created.error()};
        }
        auto ports = std::unique_ptr<DdsWorldPorts>(new DdsWorldPorts(std::move(created).value()));
        if (auto made = ports->makeEndpoints(pheromone); !made) {
            return core::Error{made.error()};
        }
        return std::unique_ptr<WorldPorts>(std::move(ports));
    }

    void sendControl(const msg::RunControl& control) override { dds::writeTo(control_, control); }
    void sendTile(const msg::AreaTile& tile) override { dds::writeTo(tiles_, tile); }
    void sendAssignment(const msg::Assignment& assignment) override {
        dds::writeTo(assignments_, assignment);
    }
    void sendPheromoneTile(const msg::PheromoneTile& tile) override { dds::writeTo(pheromoneTiles_, tile); }
    std::vector<HeardJoin> takeJoins() override { return dds::takeHeard<msg::JoinRequest>(joins_); }
    std::vector<HeardDeposit> takeDeposits() override {
        return dds::takeHeard<msg::PheromoneDeposit>(deposits_);
    }
    const dds::Presence& presence() const override { return node_->presence(); }

  private:
    explicit DdsWorldPorts(std::unique_ptr<dds::Node> node) : node_(std::move(node)) {}

    core::Status makeEndpoints(bool pheromone) {
        auto* publisher = node_->publisher();
        auto* subscriber = node_->subscriber();
        dds::EndpointBatch made;
        control_ = made(node_->writerOn<msg::RunControlPubSubType>(publisher, dds::kRunControlTopic,
                                                                   dds::kStateWriterProfile));
        tiles_ = made(node_->writerOn<msg::AreaTilePubSubType>(publisher, dds::kAreaTileTopic,
                                                               dds::kStateWriterProfile));
        assignments_ = made(node_->writerOn<msg::AssignmentPubSubType>(publisher, dds::kAssignmentTopic,
                                                                       dds::kStateWriterProfile));
        joins_ = made(node_->readerOn<msg::JoinRequestPubSubType>(subscriber, dds::kJoinRequestTopic,
                                                                  dds::kStateReaderProfile));
        if (pheromone) {
            deposits_ = made(node_->readerOn<msg::PheromoneDepositPubSubType>(
                subscriber, dds::kPheromoneDepositTopic, dds::kEventReaderProfile));
            pheromoneTiles_ = made(node_->writerOn<msg::PheromoneTilePubSubType>(
                publisher, dds::kPheromoneTileTopic, dds::kStateWriterProfile));
        }
        return made.status();
    }

    std::unique_ptr<dds::Node> node_;
    fdds::DataWriter* control_ = nullptr;
    fdds::DataWriter* tiles_ = nullptr;
    fdds::DataWriter* assignments_ = nullptr;
    fdds::DataWriter* pheromoneTiles_ = nullptr;
    fdds::DataReader* joins_ = nullptr;
    fdds::DataReader* deposits_ = nullptr;
};

}  // namespace

core::Result<std::unique_ptr<WorldPorts>> ddsWorldPorts(const dds::NetworkOptions& network, bool pheromone) {
    return DdsWorldPorts::open(network, pheromone);
}

}  // namespace swarm::world
