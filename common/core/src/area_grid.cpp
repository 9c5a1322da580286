#include "swarm/core/area_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace swarm::core {

AreaGrid::AreaGrid(int width, int height, Level fill)
    : width_(width),
      height_(height),
      insideCount_(fill > 0 ? width * height : 0),
      levels_(static_cast<std::size_t>(width) * height, fill) {}

void AreaGrid::setLevel(Cell cell, Level level) {
    Level& current = levels_[index(cell)];
    insideCount_ += (level > 0 ? 1 : 0) - (current > 0 ? 1 : 0);
    current = level;
}

AreaGrid::Level AreaGrid::maxLevel() const {
    return levels_.empty() ? Level{0} : *std::max_element(levels_.begin(), levels_.end());
}

std::optional<Cell> AreaGrid::nearestInside(const Vec2& pos) const {
    if (insideCount_ == 0) {
        return std::nullopt;
    }
    // Search square rings of growing radius around the position's cell. A cell on ring k is at least
    // k - 1 cells (centre to centre, minus the position's offset) away, so once the best distance found
    // is below that bound no farther ring can hold a nearer cell.
    const Cell origin = cellAt(pos);
    std::optional<Cell> best;
    double bestSq = std::numeric_limits<double>::infinity();
    const int maxRing = std::max(width_, height_) + std::abs(origin.row) + std::abs(origin.col) + 1;
    for (int ring = 0; ring <= maxRing; ++ring) {
        const double bound = std::max(0.0, ring - 1.0);
        if (best && bound * bound > bestSq) {
            break;
        }
        for (int dr = -ring; dr <= ring; ++dr) {
            const bool edgeRow = (dr == -ring || dr == ring);
            for (int dc = -ring; dc <= ring; dc += (edgeRow ? 1 : 2 * ring)) {
                const Cell cell{origin.row + dr, origin.col + dc};
                if (inside(cell)) {
                    const double dSq = (centre(cell) - pos).squaredNorm();
                    if (dSq < bestSq) {
                        bestSq = dSq;
                        best = cell;
                    }
                }
                if (ring == 0) {
                    break;
                }
            }
        }
    }
    return best;
}

InsideCellRanks::InsideCellRanks(const AreaGrid& grid) : grid_(grid) {
    const std::vector<AreaGrid::Level>& levels = grid.levels();
    before_.reserve(levels.size() / kBlockCells + 1);
    for (std::size_t k = 0; k < levels.size(); ++k) {
        if (k % kBlockCells == 0) {
            before_.push_back(count_);
        }
        count_ += levels[k] > 0 ? 1 : 0;
    }
}

bool changedWithin(std::span<const Cell> changed, const Vec2& position, double rangeCells) {
    const double reachSq = rangeCells * rangeCells;
    return std::any_of(changed.begin(), changed.end(), [&](const Cell& c) {
        return (AreaGrid::centre(c) - position).squaredNorm() <= reachSq;
    });
}

std::optional<Cell> InsideCellRanks::at(std::size_t k) const {
    if (k >= count_) {
        return std::nullopt;
    }
    // The last block with fewer than k + 1 inside cells before it holds the one of rank k.
    const auto block =
        static_cast<std::size_t>(std::upper_bound(before_.begin(), before_.end(), k) - before_.begin() - 1);
    const std::vector<AreaGrid::Level>& levels = grid_.levels();
    std::size_t rank = before_[block];
    for (std::size_t cell = block * kBlockCells; cell < levels.size(); ++cell) {
        if (levels[cell] > 0 && rank++ == k) {
            const auto width = static_cast<std::size_t>(grid_.width());
            return Cell{static_cast<int>(cell / width), static_cast<int>(cell % width)};
        }
    }
    return std::nullopt;  // not reached: count_ counts the cells the loop goes through
}

}  // namespace swarm::core
