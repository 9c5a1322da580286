#pragma once
/// DDS wiring of the agent's beacons (docs/dds.md, "Traffic that scales with neighbours").

#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "swarm/core/area_grid.hpp"
#include "swarm/core/result.hpp"
#include "swarm/dds/node.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm_msgs.h"

namespace swarm::agent {

using Cell = std::pair<int, int>;

/// Which cells' beacon topics a process writes on for its robots, and when a robot that changed cell may
/// stop writing on the cell it left. Pure: fed the robots' cells, the writers' matched counts and the clock.
///
/// A robot writes on the topic of the cell it stands in, and on the cell's it just left until discovery of
/// the new cell's writer has gone quiet: its matched readers unchanged for kHandoverNs. The neighbours learn
/// of a new writer through discovery, which took more than a second under load, and meanwhile they would not
/// hear a robot that had only moved (docs/dds.md). A writer the process already had in that cell, for
/// another of its robots, has long been discovered: the handover ends at once. (The monitor reads every
/// beacon on kAllBeaconsTopic, whatever the cell.)
class WritingCells {
  public:
    static constexpr long long kHandoverNs = 1'000'000'000;

    explicit WritingCells(std::size_t robots) : robots_(robots) {}

    /// Robot `slot` stands in `cell`.
    void place(std::size_t slot, Cell cell);
    /// The writer of `cell` is matched by `matched` readers at `nowNs` (its first report: just made).
    void observe(Cell cell, int matched, long long nowNs);
    /// Ends the handovers whose new cell's writer has been quiet for kHandoverNs by `nowNs`.
    void settle(long long nowNs);
    /// The cells robot `slot` writes on: its own first, then the one it left while the handover lasts.
    std::vector<Cell> cellsOf(std::size_t slot) const;
    /// Every cell some robot writes on.
    std::set<Cell> cells() const;
    /// Forgets what was observed of cells no robot writes on any more (their writers are gone).
    void forget(Cell cell) { writers_.erase(cell); }

  private:
    struct Robot {
        std::optional<Cell> cell;
        std::optional<Cell> leaving;  ///< the cell just left, until the handover is done
    };
    struct Writer {
        int matched = 0;
        long long lastChangeNs = 0;  ///< when `matched` last changed, or the writer was made
    };
    std::vector<Robot> robots_;
    std::map<Cell, Writer> writers_;
};

/// A process's beacon writers: one per cell its robots write on (WritingCells), shared by them.
class BeaconWriters {
  public:
    BeaconWriters(dds::Node& node, eprosima::fastdds::dds::Publisher* publisher, double cellSize,
                  std::size_t robots)
        : node_(node), publisher_(publisher), cellSize_(cellSize), cells_(robots) {}

    /// Robot `slot` stands at `pos`.
    void place(std::size_t slot, const core::Vec2& pos) {
        cells_.place(slot, dds::beaconCell(pos.x(), pos.y(), cellSize_));
    }
    /// Makes the writers the robots need now, ends the handovers that are done and removes the writers no
    /// robot needs; fails with the message of a writer that could not be made.
    core::Status update(long long nowNs);
    /// Writes robot `slot`'s beacon on each of its cells' topics.
    void write(std::size_t slot, const msg::Beacon& beacon);

  private:
    core::Status makeMissing(long long nowNs);
    void removeUnused();

    dds::Node& node_;
    eprosima::fastdds::dds::Publisher* publisher_;
    double cellSize_;
    WritingCells cells_;
    std::map<Cell, eprosima::fastdds::dds::DataWriter*> writers_;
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
    std::set<Cell> cells_;  ///< the robots' cells that readers_ was made for
    std::map<std::string, eprosima::fastdds::dds::DataReader*> readers_;
};

}  // namespace swarm::agent
