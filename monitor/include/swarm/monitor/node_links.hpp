#pragma once
/// Delivery between the nodes (hosts) the robots run on (docs/orchestrators.md, "Beacons between nodes").
/// Each telemetry sample of a settled run says how many of its neighbours a robot held fresh, by the
/// senders' node; the monitor's own view says how many it should have held on each node. Summed per pair
/// of nodes, from the senders' node to the receiver's, that is the run's delivery between them. Judged
/// window by window (the samples between two judge() calls), a pair whose delivery falls below a half is
/// reported cut, and heard again once it is back at 90 %. Pure: no DDS.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "swarm_msgs.h"

namespace swarm::monitor {

class NodeLinks {
  public:
    using Pair = std::pair<std::string, std::string>;  ///< (senders' node, receivers' node)
    struct Count {
        std::uint64_t expected =
            0;                    ///< neighbours on the senders' node within d_max, as the monitor saw them
        std::uint64_t heard = 0;  ///< of them, those the receiver held fresh
    };
    struct Change {
        Pair pair;
        bool cut = false;  ///< true: below a half; false: heard again
        double delivery = 0.0;
    };
    /// A pair is judged in a window with at least this many neighbours expected.
    static constexpr std::uint64_t kJudgedFrom = 5;
    static constexpr double kCutBelow = 0.5;
    static constexpr double kHeardFrom = 0.9;
    /// Where a telemetry names no node that dds::isNodeName takes.
    static constexpr const char* kUnnamed = "unnamed";

    /// Robot `id` runs on node `node`, as its telemetry says.
    void place(std::uint32_t id, const std::string& node);
    /// The node of robot `id`; null until its telemetry came.
    const std::string* nodeOf(std::uint32_t id) const;
    /// The name of the node with key `key` (dds::nodeKey) among those placed; null when none.
    const std::string* nameOf(std::uint32_t key) const;

    /// Robot `receiver` should hear the robots `inRange` and says (`heardByNode`, from its telemetry) how
    /// many it held fresh on each node: counted per pair. Robots whose node is not known yet are left out.
    void count(std::uint32_t receiver, const std::vector<std::uint32_t>& inRange,
               const std::vector<msg::NodeDelivery>& heardByNode);
    /// The pairs whose state changed over the window since the last call.
    std::vector<Change> judge();

    /// The run's counts so far, by pair.
    const std::map<Pair, Count>& total() const { return total_; }
    /// Continues from a checkpoint's counts.
    void resume(std::map<Pair, Count> total) { total_ = std::move(total); }
    /// The robots placed on each node, by node name, in id order.
    std::map<std::string, std::vector<std::uint32_t>> robotsByNode() const;

  private:
    std::map<std::uint32_t, std::string> nodes_;  // by robot
    std::map<std::uint32_t, std::string> names_;  // by node key
    std::map<Pair, Count> total_;
    std::map<Pair, Count> window_;
    std::map<Pair, bool> cut_;
};

}  // namespace swarm::monitor
