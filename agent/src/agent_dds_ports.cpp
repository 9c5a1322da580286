#include "swarm/agent/agent_dds_ports.hpp"

#include <optional>

#include "swarm/agent/beacon_links.hpp"
#include "swarm/dds/state_readers.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm_msgsPubSubTypes.h"

namespace swarm::agent {

namespace fdds = eprosima::fastdds::dds;

namespace {

class DdsAgentPorts final : public AgentPorts {
  public:
    static core::Result<std::unique_ptr<AgentPorts>> open(const dds::NetworkOptions& network,
                                                          const std::string& name) {
        auto created = dds::Node::create(network, name);
        if (!created) {
            return core::Error{created.error()};
        }
        auto ports = std::unique_ptr<DdsAgentPorts>(new DdsAgentPorts(std::move(created).value()));
        if (auto made = ports->makeEndpoints(); !made) {
            return core::Error{made.error()};
        }
        return std::unique_ptr<AgentPorts>(std::move(ports));
    }

    dds::SenderKey key() const override { return node_->key(); }
    const dds::Presence& presence() const override { return node_->presence(); }

    dds::HeardState takeState() override { return dds::takeState(state_); }
    bool controlWaiting() const override { return state_.control->get_unread_count() > 0; }
    void waitForState(long long timeoutNs) override { stateArrives_->waitFor(timeoutNs); }
    void sendJoin(const msg::JoinRequest& request) override { dds::writeTo(join_, request); }

    void openBeacons(double cellSize, std::size_t robots) override {
        writers_.emplace(*node_, beaconPublisher_, cellSize, robots);
        readers_.emplace(*node_, cellSize);
    }
    core::Status followRobots(std::span<const core::Vec2> positions, long long nowNs) override {
        for (std::size_t slot = 0; slot < positions.size(); ++slot) {
            writers_->place(slot, positions[slot]);
        }
        if (auto written = writers_->update(nowNs); !written) {
            return written;
        }
        return readers_->follow(positions);
    }
    void sendBeacon(std::size_t slot, const msg::Beacon& beacon) override {
        writers_->write(slot, beacon);
        dds::writeTo(allBeacons_, beacon);
    }
    std::vector<dds::Heard<msg::Beacon>> takeBeacons() override {
        std::vector<dds::Heard<msg::Beacon>> taken;
        readers_->takeAll([&](const msg::Beacon& b, const fdds::SampleInfo& info) {
            taken.push_back({b, dds::senderOf(info), info.reception_timestamp.to_ns()});
        });
        return taken;
    }
    void takeMailboxes() override { node_->takeMailboxes(); }

    void sendTelemetry(const msg::Telemetry& telemetry) override { dds::writeTo(telemetry_, telemetry); }
    MonitorMatch monitorMatch() const override {
        return {dds::matchedReaders(telemetry_) > 0, dds::matchedReaders(allBeacons_) > 0};
    }
    core::Status makeTelemetryWriterAgain() override {
        return makeAgain(eventPublisher_, telemetry_,
                         node_->writerOn<msg::TelemetryPubSubType>(eventPublisher_, dds::kTelemetryTopic,
                                                                   dds::kEventWriterProfile));
    }
    core::Status makeEveryBeaconWriterAgain() override {
        return makeAgain(beaconPublisher_, allBeacons_,
                         node_->writerOn<msg::BeaconPubSubType>(beaconPublisher_, dds::kAllBeaconsTopic,
                                                                dds::kBeaconWriterProfile));
    }

    core::Status openPheromone() override {
        dds::EndpointBatch made;
        pheromoneTiles_ = made(node_->readerOn<msg::PheromoneTilePubSubType>(
            stateSubscriber_, dds::kPheromoneTileTopic, dds::kStateReaderProfile));
        deposits_ = made(node_->writerOn<msg::PheromoneDepositPubSubType>(
            eventPublisher_, dds::kPheromoneDepositTopic, dds::kEventWriterProfile));
        return made.status();
    }
    std::vector<dds::Heard<msg::PheromoneTile>> takePheromoneTiles() override {
        return dds::takeHeard<msg::PheromoneTile>(pheromoneTiles_);
    }
    void sendDeposit(const msg::PheromoneDeposit& deposit) override { dds::writeTo(deposits_, deposit); }

  private:
    explicit DdsAgentPorts(std::unique_ptr<dds::Node> node) : node_(std::move(node)) {}

    /// The state readers and the join and telemetry writers on one subscriber and publisher; every robot's
    /// beacon, the most frequent samples by far, on a publisher of their own.
    core::Status makeEndpoints() {
        stateSubscriber_ = node_->subscriber();
        eventPublisher_ = node_->publisher();
        beaconPublisher_ = node_->publisher();
        dds::EndpointBatch made;
        state_ = dds::stateReadersOn(*node_, stateSubscriber_, made);
        join_ = made(node_->writerOn<msg::JoinRequestPubSubType>(eventPublisher_, dds::kJoinRequestTopic,
                                                                 dds::kStateWriterProfile));
        telemetry_ = made(node_->writerOn<msg::TelemetryPubSubType>(eventPublisher_, dds::kTelemetryTopic,
                                                                    dds::kEventWriterProfile));
        allBeacons_ = made(node_->writerOn<msg::BeaconPubSubType>(beaconPublisher_, dds::kAllBeaconsTopic,
                                                                  dds::kBeaconWriterProfile));
        if (!made.status()) {
            return made.status();
        }
        stateArrives_.emplace(
            std::vector<fdds::DataReader*>{state_.control, state_.tiles, state_.assignments});
        return {};
    }

    /// `writer` replaced by `made`, made beside it: the old one is deleted once the new one exists.
    core::Status makeAgain(fdds::Publisher* publisher, fdds::DataWriter*& writer,
                           core::Result<fdds::DataWriter*> made) {
        if (!made) {
            return core::Error{made.error()};
        }
        node_->remove(publisher, writer);
        writer = made.value();
        return {};
    }

    std::unique_ptr<dds::Node> node_;  ///< first, so last to go: after every endpoint and wait on it
    fdds::Subscriber* stateSubscriber_ = nullptr;
    fdds::Publisher* eventPublisher_ = nullptr;
    fdds::Publisher* beaconPublisher_ = nullptr;
    dds::StateReaders state_;
    std::optional<dds::DataWait> stateArrives_;
    fdds::DataWriter* join_ = nullptr;
    fdds::DataWriter* telemetry_ = nullptr;
    fdds::DataWriter* allBeacons_ = nullptr;  ///< every robot's beacon, for the monitor
    std::optional<BeaconWriters> writers_;
    std::optional<BeaconReaders> readers_;
    fdds::DataReader* pheromoneTiles_ = nullptr;
    fdds::DataWriter* deposits_ = nullptr;
};

}  // namespace

core::Result<std::unique_ptr<AgentPorts>> ddsAgentPorts(const dds::NetworkOptions& network,
                                                        const std::string& name) {
    return DdsAgentPorts::open(network, name);
}

}  // namespace swarm::agent
