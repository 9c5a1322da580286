#pragma once
/// The shared pheromone field of a BAPS run (core::PheromoneField) as DDS tiles: the world, which owns the
/// field, publishes after each tick the tiles that hold any pheromone (and once more, as zeros, a tile that
/// has just lost the last of it); every agent assembles its own copy, from which its controller reads.

#include <cstdint>
#include <optional>
#include <vector>

#include "swarm/core/pheromone.hpp"
#include "swarm/dds/area_tiles.hpp"
#include "swarm_msgs.h"

namespace swarm::dds {

/// Cuts `field`, as stepped through `tick`, into the tiles to publish. `sentNonZero` (one flag per tile,
/// sized on first use) says which tiles went out holding pheromone last time and is updated.
std::vector<msg::PheromoneTile> cutPheromoneTiles(const core::PheromoneField& field, std::uint32_t tick,
                                                  std::vector<bool>& sentNonZero);

/// A copy of the world's field, from its tiles, for a map of the given size. A tile never received holds
/// no pheromone, which is the field's state until robots lay some.
class PheromoneAssembler {
  public:
    explicit PheromoneAssembler(const core::AreaGrid& area);

    /// Applies a tile newer than the one held at its place; Malformed: another map size, a tile id or
    /// cells the map does not have, levels that do not fill it or are negative or not finite.
    TileOutcome apply(const msg::PheromoneTile& tile);
    const core::PheromoneField& field() const { return field_; }
    /// The newest tick of any tile applied; nullopt before the first.
    std::optional<std::uint32_t> newestTick() const { return newest_; }

  private:
    core::PheromoneField field_;
    std::vector<std::optional<std::uint32_t>> tileTicks_;
    std::optional<std::uint32_t> newest_;
};

}  // namespace swarm::dds
