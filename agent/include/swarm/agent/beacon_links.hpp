#pragma once
/// DDS wiring of the agent's beacons (docs/dds.md, "Traffic that scales with neighbours").

#include <map>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "swarm/core/area_grid.hpp"
#include "swarm/core/result.hpp"
#include "swarm/dds/node.hpp"
#include "swarm_msgs.h"

namespace swarm::agent {

/// One robot's beacon writer: on the topic of the cell it stands in. Moving to another cell replaces it.
///
/// The writer of the cell just left stays, carrying the same beacons, until discovery of the new writer
/// has gone quiet: no reader has matched it for kHandoverNs. The neighbours learn of the new writer through
/// discovery, which took more than a second under load, and meanwhile they would not hear a robot that had
/// only moved (docs/dds.md). (The monitor reads every beacon on kAllBeaconsTopic, whatever the cell.)
class BeaconWriter {
  public:
    BeaconWriter(dds::Node& node, eprosima::fastdds::dds::Publisher* publisher, double cellSize)
        : node_(node), publisher_(publisher), cellSize_(cellSize) {}

    /// Follows the robot to `pos`; fails with the message of a writer that could not be made.
    core::Status moveTo(const core::Vec2& pos, long long nowNs);
    /// Writes `beacon` on the current cell's topic, and on the cell's just left until the handover is done.
    void write(msg::Beacon& beacon, long long nowNs);

  private:
    dds::Node& node_;
    eprosima::fastdds::dds::Publisher* publisher_;
    double cellSize_;
    std::pair<int, int> cell_{0, 0};
    eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
    std::pair<int, int> leavingCell_{0, 0};
    // The writer of the cell just left, until the handover is done.
    eprosima::fastdds::dds::DataWriter* leaving_ = nullptr;
    int matched_ = 0;              ///< readers the current writer had matched at the last write
    long long lastMatchedNs_ = 0;  ///< when that count last changed (or the robot changed cell)
};

/// The beacon topics a process reads for robots standing at `positions`: each robot's cell and the eight
/// around it, once however many of its robots need a topic, in a fixed order.
std::vector<std::string> beaconTopicsToRead(std::span<const core::Vec2> positions, double cellSize);

/// A process's beacon readers: one per topic any of its robots needs (beaconTopicsToRead). A beacon reaches
/// the process once, whichever of its robots it is for; each robot's intake keeps what its perception can
/// use.
class BeaconReaders {
  public:
    BeaconReaders(dds::Node& node, double cellSize)
        : node_(node), cellSize_(cellSize), subscriber_(node.subscriber()) {}

    /// Reads what robots at `positions` need, and no more; fails with the message of a reader that could not
    /// be made.
    core::Status follow(std::span<const core::Vec2> positions);

    template <typename Visit>
    void takeAll(Visit&& visit) {
        for (auto& [name, reader] : readers_) {
            dds::takeAll<msg::Beacon>(reader, visit);
        }
    }

  private:
    dds::Node& node_;
    double cellSize_;
    eprosima::fastdds::dds::Subscriber* subscriber_;
    std::set<std::pair<int, int>> cells_;  ///< the robots' cells that readers_ was made for
    std::map<std::string, eprosima::fastdds::dds::DataReader*> readers_;
};

}  // namespace swarm::agent
