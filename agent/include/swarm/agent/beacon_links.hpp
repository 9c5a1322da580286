#pragma once
/// DDS wiring of the agent's beacons (docs/dds.md, "Beacons by cell").

#include <map>
#include <string>
#include <utility>

#include "swarm/core/area_grid.hpp"
#include "swarm/core/result.hpp"
#include "swarm/dds/node.hpp"
#include "swarm_msgs.h"

namespace swarm::agent {

/// The agent's beacon endpoints: a writer on the topic of the cell it stands in, readers on the topics
/// of that cell and the eight around it. Moving to another cell replaces only what changed.
///
/// The writer of the cell just left stays, carrying the same beacons, until the new writer has been
/// matched by a reader other than our own (the monitor reads every cell) and kHandoverNs have passed:
/// the monitor and the neighbours learn of the new writer through discovery, which took more than a
/// second under load, and meanwhile they took a robot that had only moved for a silent one (docs/dds.md).
class BeaconLinks {
  public:
    BeaconLinks(dds::Node& node, double cellSize)
        : node_(node), cellSize_(cellSize), publisher_(node.publisher()), subscriber_(node.subscriber()) {}

    /// Follows the robot to `pos`; fails with the message of an endpoint that could not be made.
    core::Status moveTo(const core::Vec2& pos, long long nowNs);
    /// Writes `beacon` on the current cell's topic, and on the cell's just left until the handover is done.
    void write(msg::Beacon& beacon, long long nowNs);

    template <typename Visit>
    void takeAll(Visit&& visit) {
        for (auto& [name, reader] : readers_) {
            dds::takeAll<msg::Beacon>(reader, visit);
        }
    }

  private:
    /// Our own reader of our own cell always matches our writer; anything more is someone else.
    static bool matchedBeyondOurselves(eprosima::fastdds::dds::DataWriter* writer) {
        return dds::matchedReaders(writer) >= 2;
    }

    dds::Node& node_;
    double cellSize_;
    eprosima::fastdds::dds::Publisher* publisher_;
    eprosima::fastdds::dds::Subscriber* subscriber_;
    std::pair<int, int> cell_{0, 0};
    eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
    std::pair<int, int> leavingCell_{0, 0};
    // The writer of the cell just left, until the handover is done.
    eprosima::fastdds::dds::DataWriter* leaving_ = nullptr;
    long long leftAtNs_ = 0;
    std::map<std::string, eprosima::fastdds::dds::DataReader*> readers_;
};

}  // namespace swarm::agent
