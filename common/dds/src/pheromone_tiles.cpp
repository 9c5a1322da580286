#include "swarm/dds/pheromone_tiles.hpp"

#include <algorithm>
#include <cmath>

namespace swarm::dds {

namespace {

int tilesAcross(int cells) {
    return (cells + kTileCells - 1) / kTileCells;
}

}  // namespace

std::vector<msg::PheromoneTile> cutPheromoneTiles(const core::PheromoneField& field, std::uint32_t tick,
                                                  std::vector<bool>& sentNonZero) {
    const int tileCols = tilesAcross(field.width());
    const int tileRows = tilesAcross(field.height());
    sentNonZero.resize(static_cast<std::size_t>(tileCols) * tileRows, false);
    std::vector<msg::PheromoneTile> tiles;
    for (int ty = 0; ty < tileRows; ++ty) {
        for (int tx = 0; tx < tileCols; ++tx) {
            const std::size_t id = static_cast<std::size_t>(ty) * tileCols + tx;
            const int col0 = tx * kTileCells;
            const int row0 = ty * kTileCells;
            const int cols = std::min(kTileCells, field.width() - col0);
            const int rows = std::min(kTileCells, field.height() - row0);
            std::vector<float> levels;
            levels.reserve(static_cast<std::size_t>(cols) * rows);
            bool holdsAny = false;
            for (int r = row0; r < row0 + rows; ++r) {
                for (int c = col0; c < col0 + cols; ++c) {
                    levels.push_back(static_cast<float>(field.at({r, c})));
                    holdsAny = holdsAny || levels.back() > 0.0F;
                }
            }
            if (!holdsAny && !sentNonZero[id]) {
                continue;  // its readers hold zeros here already
            }
            sentNonZero[id] = holdsAny;
            msg::PheromoneTile tile;
            tile.tile_id(static_cast<std::uint32_t>(id));
            tile.tick(tick);
            tile.map_width(static_cast<std::uint32_t>(field.width()));
            tile.map_height(static_cast<std::uint32_t>(field.height()));
            tile.origin_col(static_cast<std::uint32_t>(col0));
            tile.origin_row(static_cast<std::uint32_t>(row0));
            tile.cols(static_cast<std::uint32_t>(cols));
            tile.rows(static_cast<std::uint32_t>(rows));
            tile.levels(std::move(levels));
            tiles.push_back(std::move(tile));
        }
    }
    return tiles;
}

PheromoneAssembler::PheromoneAssembler(const core::AreaGrid& area)
    : field_(area),
      tileTicks_(static_cast<std::size_t>(tilesAcross(area.width())) * tilesAcross(area.height())) {}

TileOutcome PheromoneAssembler::apply(const msg::PheromoneTile& tile) {
    const int tileCols = tilesAcross(field_.width());
    const std::uint64_t col0 = tile.origin_col();
    const std::uint64_t row0 = tile.origin_row();
    const bool fits =
        tile.map_width() == static_cast<std::uint32_t>(field_.width()) &&
        tile.map_height() == static_cast<std::uint32_t>(field_.height()) &&
        tile.tile_id() < tileTicks_.size() && col0 == std::uint64_t{tile.tile_id() % tileCols} * kTileCells &&
        row0 == std::uint64_t{tile.tile_id() / tileCols} * kTileCells &&
        tile.cols() ==
            static_cast<std::uint32_t>(std::min<std::uint64_t>(kTileCells, field_.width() - col0)) &&
        tile.rows() ==
            static_cast<std::uint32_t>(std::min<std::uint64_t>(kTileCells, field_.height() - row0)) &&
        tile.levels().size() == std::uint64_t{tile.cols()} * tile.rows() &&
        std::all_of(tile.levels().begin(), tile.levels().end(),
                    [](float v) { return std::isfinite(v) && v >= 0.0F; });
    if (!fits) {
        return TileOutcome::Malformed;
    }
    auto& held = tileTicks_[tile.tile_id()];
    if (held && *held >= tile.tick()) {
        return TileOutcome::Stale;
    }
    held = tile.tick();
    newest_ = std::max(newest_.value_or(0), tile.tick());
    std::size_t k = 0;
    for (std::uint32_t r = 0; r < tile.rows(); ++r) {
        for (std::uint32_t c = 0; c < tile.cols(); ++c) {
            field_.set({static_cast<int>(row0 + r), static_cast<int>(col0 + c)}, tile.levels()[k++]);
        }
    }
    return TileOutcome::Applied;
}

}  // namespace swarm::dds
