#include "swarm/monitor/monitor_dds_ports.hpp"

#include "swarm/dds/state_readers.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm_msgsPubSubTypes.h"

namespace swarm::monitor {

namespace {

class DdsMonitorPorts final : public MonitorPorts {
  public:
    static core::Result<std::unique_ptr<MonitorPorts>> open(const dds::NetworkOptions& network) {
        auto created = dds::Node::create(network, "monitor");
        if (!created) {
            return core::Error{created.error()};
        }
        auto ports = std::unique_ptr<DdsMonitorPorts>(new DdsMonitorPorts(std::move(created).value()));
        if (auto made = ports->makeReaders(); !made) {
            return core::Error{made.error()};
        }
        return std::unique_ptr<MonitorPorts>(std::move(ports));
    }

    dds::HeardState takeState() override { return dds::takeState(state_); }
    std::vector<dds::Heard<msg::Beacon>> takeBeacons() override {
        return dds::takeHeard<msg::Beacon>(beacons_);
    }
    std::vector<dds::Heard<msg::Telemetry>> takeTelemetry() override {
        return dds::takeHeard<msg::Telemetry>(telemetry_);
    }
    const dds::Presence& presence() const override { return node_->presence(); }

  private:
    explicit DdsMonitorPorts(std::unique_ptr<dds::Node> node) : node_(std::move(node)) {}

    /// The state and telemetry readers share a subscriber; the beacons, the most frequent samples by far,
    /// have one of their own.
    core::Status makeReaders() {
        auto* stateSubscriber = node_->subscriber();
        dds::EndpointBatch made;
        state_ = dds::stateReadersOn(*node_, stateSubscriber, made);
        telemetry_ = made(node_->readerOn<msg::TelemetryPubSubType>(stateSubscriber, dds::kTelemetryTopic,
                                                                    dds::kEventReaderProfile));
        beacons_ = made(node_->readerOn<msg::BeaconPubSubType>(node_->subscriber(), dds::kAllBeaconsTopic,
                                                               dds::kBeaconReaderProfile));
        return made.status();
    }

    std::unique_ptr<dds::Node> node_;
    dds::StateReaders state_;
    eprosima::fastdds::dds::DataReader* telemetry_ = nullptr;
    eprosima::fastdds::dds::DataReader* beacons_ = nullptr;
};

}  // namespace

core::Result<std::unique_ptr<MonitorPorts>> ddsMonitorPorts(const dds::NetworkOptions& network) {
    return DdsMonitorPorts::open(network);
}

}  // namespace swarm::monitor
