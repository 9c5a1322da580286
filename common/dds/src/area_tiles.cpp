#include "swarm/dds/area_tiles.hpp"

#include <algorithm>
#include <cmath>

#include "swarm/core/pgm.hpp"

namespace swarm::dds {

std::vector<std::uint8_t> runLengthEncode(std::span<const std::uint8_t> levels) {
    std::vector<std::uint8_t> runs;
    for (std::size_t i = 0; i < levels.size();) {
        std::size_t run = 1;
        while (i + run < levels.size() && levels[i + run] == levels[i] && run < 255) {
            ++run;
        }
        runs.push_back(static_cast<std::uint8_t>(run));
        runs.push_back(levels[i]);
        i += run;
    }
    return runs;
}

std::optional<std::vector<std::uint8_t>> runLengthDecode(std::span<const std::uint8_t> runs,
                                                         std::size_t cells) {
    if (runs.size() % 2 != 0) {
        return std::nullopt;
    }
    std::vector<std::uint8_t> levels;
    levels.reserve(cells);
    for (std::size_t i = 0; i < runs.size(); i += 2) {
        if (runs[i] == 0 || levels.size() + runs[i] > cells) {
            return std::nullopt;
        }
        levels.insert(levels.end(), runs[i], runs[i + 1]);
    }
    if (levels.size() != cells) {
        return std::nullopt;
    }
    return levels;
}

std::vector<msg::AreaTile> cutTiles(const core::AreaGrid& grid, std::uint32_t version,
                                    const std::vector<core::Cell>* changed) {
    const int tileCols = (grid.width() + kTileCells - 1) / kTileCells;
    const int tileRows = (grid.height() + kTileCells - 1) / kTileCells;
    std::vector<bool> wanted(static_cast<std::size_t>(tileCols) * tileRows, changed == nullptr);
    if (changed != nullptr) {
        for (const core::Cell& c : *changed) {
            wanted[static_cast<std::size_t>(c.row / kTileCells) * tileCols + c.col / kTileCells] = true;
        }
    }
    const auto count = static_cast<std::uint32_t>(std::count(wanted.begin(), wanted.end(), true));
    std::vector<msg::AreaTile> tiles;
    for (int ty = 0; ty < tileRows; ++ty) {
        for (int tx = 0; tx < tileCols; ++tx) {
            const std::size_t id = static_cast<std::size_t>(ty) * tileCols + tx;
            if (!wanted[id]) {
                continue;
            }
            msg::AreaTile tile;
            tile.tile_id(static_cast<std::uint32_t>(id));
            tile.map_version(version);
            tile.map_width(static_cast<std::uint32_t>(grid.width()));
            tile.map_height(static_cast<std::uint32_t>(grid.height()));
            tile.tile_size(kTileCells);
            tile.tiles_in_version(count);
            const int col0 = tx * kTileCells;
            const int row0 = ty * kTileCells;
            const int cols = std::min(kTileCells, grid.width() - col0);
            const int rows = std::min(kTileCells, grid.height() - row0);
            tile.origin_col(static_cast<std::uint32_t>(col0));
            tile.origin_row(static_cast<std::uint32_t>(row0));
            tile.cols(static_cast<std::uint32_t>(cols));
            tile.rows(static_cast<std::uint32_t>(rows));
            std::vector<std::uint8_t> levels;
            levels.reserve(static_cast<std::size_t>(cols) * rows);
            for (int r = row0; r < row0 + rows; ++r) {
                for (int c = col0; c < col0 + cols; ++c) {
                    levels.push_back(grid.level({r, c}));
                }
            }
            tile.levels(runLengthEncode(levels));
            tiles.push_back(std::move(tile));
        }
    }
    return tiles;
}

TileOutcome AreaAssembler::apply(const msg::AreaTile& tile) {
    const std::uint64_t width = tile.map_width();
    const std::uint64_t height = tile.map_height();
    const std::uint64_t size = tile.tile_size();
    const bool fits = width >= 1 && height >= 1 && width <= core::kMaxMapSide &&
                      height <= core::kMaxMapSide && size == kTileCells && tile.cols() <= size &&
                      tile.rows() <= size && std::uint64_t{tile.origin_col()} + tile.cols() <= width &&
                      std::uint64_t{tile.origin_row()} + tile.rows() <= height;
    const auto levels =
        fits ? runLengthDecode(tile.levels(), std::size_t{tile.cols()} * tile.rows()) : std::nullopt;
    if (!levels) {
        return TileOutcome::Malformed;
    }
    if (tileVersions_.empty()) {
        grid_ = core::AreaGrid(static_cast<int>(width), static_cast<int>(height));
        tileVersions_.assign(((width + size - 1) / size) * ((height + size - 1) / size), std::nullopt);
    } else if (static_cast<std::uint64_t>(grid_.width()) != width ||
               static_cast<std::uint64_t>(grid_.height()) != height) {
        return TileOutcome::Malformed;  // a run's map keeps its size
    }
    if (tile.tile_id() >= tileVersions_.size()) {
        return TileOutcome::Malformed;
    }
    auto& held = tileVersions_[tile.tile_id()];
    if (held && *held >= tile.map_version()) {
        return TileOutcome::Stale;
    }
    const bool update = held.has_value();
    haveTiles_ += update ? 0 : 1;
    held = tile.map_version();
    version_ = std::max(version_, tile.map_version());
    const int col0 = static_cast<int>(tile.origin_col());
    const int row0 = static_cast<int>(tile.origin_row());
    std::size_t k = 0;
    for (int r = row0; r < row0 + static_cast<int>(tile.rows()); ++r) {
        for (int c = col0; c < col0 + static_cast<int>(tile.cols()); ++c) {
            if (grid_.contains({r, c}) && grid_.level({r, c}) != (*levels)[k]) {
                grid_.setLevel({r, c}, (*levels)[k]);
                if (update) {
                    changes_.push_back({r, c});
                }
            }
            ++k;
        }
    }
    return TileOutcome::Applied;
}

std::vector<core::Cell> AreaAssembler::takeChanges() {
    std::vector<core::Cell> out;
    out.swap(changes_);
    return out;
}

}  // namespace swarm::dds
