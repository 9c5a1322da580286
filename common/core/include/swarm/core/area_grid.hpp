#pragma once
/// The task area as a grid of cells with density levels.
///
/// Coordinates (used everywhere in swarm-dvf): positions are in cell units. Cell (row r, column c)
/// covers [c, c+1) x [r, r+1), so the top-left cell's centre is (0.5, 0.5); x grows with the column
/// (to the right), y grows with the row (downwards, as in the map image).
///
/// A cell's level is 0 when it is outside the area or an obstacle, and k >= 1 when it is inside the
/// area at density level k. Everything beyond the grid's edge counts as outside.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace swarm::core {

using Vec2 = Eigen::Vector2d;

struct Cell {
    int row = 0;
    int col = 0;
    friend bool operator==(const Cell&, const Cell&) = default;
};

class AreaGrid {
  public:
    using Level = std::uint8_t;

    AreaGrid() = default;
    /// A grid of `width` x `height` cells, all at `fill`.
    AreaGrid(int width, int height, Level fill = 0);

    int width() const { return width_; }
    int height() const { return height_; }
    bool contains(Cell cell) const {
        return cell.row >= 0 && cell.col >= 0 && cell.row < height_ && cell.col < width_;
    }
    /// Level of a cell; 0 for cells beyond the edge.
    Level level(Cell cell) const { return contains(cell) ? levels_[index(cell)] : Level{0}; }
    bool inside(Cell cell) const { return level(cell) > 0; }
    void setLevel(Cell cell, Level level);

    /// The cell a position falls in (it may lie beyond the edge).
    static Cell cellAt(const Vec2& pos) {
        return {static_cast<int>(std::floor(pos.y())), static_cast<int>(std::floor(pos.x()))};
    }
    static Vec2 centre(Cell cell) { return {cell.col + 0.5, cell.row + 0.5}; }
    Level levelAt(const Vec2& pos) const { return level(cellAt(pos)); }
    bool insideAt(const Vec2& pos) const { return levelAt(pos) > 0; }

    /// Number of cells inside the area (level >= 1).
    int insideCount() const { return insideCount_; }
    Level maxLevel() const;
    /// The inside cell whose centre is nearest to `pos`, or nothing when the area is empty.
    std::optional<Cell> nearestInside(const Vec2& pos) const;

    const std::vector<Level>& levels() const { return levels_; }
    std::size_t index(Cell cell) const { return static_cast<std::size_t>(cell.row) * width_ + cell.col; }

    friend bool operator==(const AreaGrid& a, const AreaGrid& b) {
        return a.width_ == b.width_ && a.height_ == b.height_ && a.levels_ == b.levels_;
    }

  private:
    int width_ = 0;
    int height_ = 0;
    int insideCount_ = 0;
    std::vector<Level> levels_;
};

/// Whether any of the `changed` cells has its centre within `rangeCells` of `position`: a change of the map
/// a robot there must look at again (a converged robot is released). The one rule of swarm sim and the
/// agents, both fed the cells whose level changed.
bool changedWithin(std::span<const Cell> changed, const Vec2& position, double rangeCells);

/// The inside cells of a grid by rank, the k-th in row-major order, without listing them (a list of every
/// inside cell is 8 bytes a cell: 100 MB at 4096 x 4096). Reads the grid it was made of, which must stay as
/// it was.
class InsideCellRanks {
  public:
    explicit InsideCellRanks(const AreaGrid& grid);

    std::size_t count() const { return count_; }
    /// The inside cell of rank k; none when k >= count().
    std::optional<Cell> at(std::size_t k) const;

  private:
    static constexpr std::size_t kBlockCells = 64;

    const AreaGrid& grid_;
    std::size_t count_ = 0;
    std::vector<std::size_t> before_;  // inside cells in the blocks of kBlockCells before block b
};

}  // namespace swarm::core
