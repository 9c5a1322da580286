#pragma once
/// The area map as DDS tiles: the world cuts its grid into square tiles and republishes only the
/// tiles a change touched; readers (agents, monitor) assemble their own copy.

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "swarm/core/area_grid.hpp"
#include "swarm_msgs.h"

namespace swarm::dds {

inline constexpr int kTileCells = 32;

/// A tile's cells as (run 1..255, level) pairs, row-major: most tiles of a map are one level, or a few runs,
/// and a 1,000-robot map's 361 tiles sent whole to 100 processes at once overflowed the world's and the
/// agents' sockets (docs/dds.md, "Robots sharing a process").
std::vector<std::uint8_t> runLengthEncode(std::span<const std::uint8_t> levels);
/// The `cells` levels `runs` codes; nullopt when it does not code exactly that many (an odd length, a zero
/// run).
std::optional<std::vector<std::uint8_t>> runLengthDecode(std::span<const std::uint8_t> runs,
                                                         std::size_t cells);

/// Tiles of `grid` for `version`: all of them, or only those containing a cell of `changed`.
std::vector<msg::AreaTile> cutTiles(const core::AreaGrid& grid, std::uint32_t version,
                                    const std::vector<core::Cell>* changed = nullptr);

/// What AreaAssembler::apply did with a tile.
enum class TileOutcome {
    Applied,    ///< the grid now holds it
    Stale,      ///< not newer than the version held: ignored
    Malformed,  ///< not cut as the world cuts (kTileCells a side, levels run-length coded), or does not fit a
                ///< map (at most core::kMaxMapSide a side, the size its first tile gave): ignored
};

/// Rebuilds a grid from tiles arriving in any order, keeping the newest version of each tile.
class AreaAssembler {
  public:
    TileOutcome apply(const msg::AreaTile& tile);
    /// True once every tile of the map has arrived at least once.
    bool complete() const { return haveTiles_ > 0 && haveTiles_ == tileVersions_.size(); }
    const core::AreaGrid& grid() const { return grid_; }
    /// Highest map version applied so far.
    std::uint32_t version() const { return version_; }
    /// The cells whose level a newer version of their tile changed since the last call (a tile's first
    /// arrival changes none: that is the map being received), then forgets them.
    std::vector<core::Cell> takeChanges();

  private:
    core::AreaGrid grid_;
    std::vector<std::optional<std::uint32_t>> tileVersions_;
    std::size_t haveTiles_ = 0;
    std::uint32_t version_ = 0;
    std::vector<core::Cell> changes_;
};

}  // namespace swarm::dds
