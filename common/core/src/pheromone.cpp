#include "swarm/core/pheromone.hpp"

#include <numeric>

namespace swarm::core {

PheromoneField::PheromoneField(const AreaGrid& area)
    : width_(area.width()),
      height_(area.height()),
      levels_(static_cast<std::size_t>(area.width()) * static_cast<std::size_t>(area.height()), 0.0),
      scratch_(levels_.size(), 0.0) {}

void PheromoneField::deposit(const Vec2& pos, double amount, const AreaGrid& area) {
    const Cell cell = AreaGrid::cellAt(pos);
    if (area.inside(cell) && cell.row < height_ && cell.col < width_) {
        levels_[static_cast<std::size_t>(cell.row) * width_ + cell.col] += amount;
    }
}

void PheromoneField::step(const PheromoneParams& params, const AreaGrid& area) {
    const auto index = [this](int row, int col) { return static_cast<std::size_t>(row) * width_ + col; };
    const int neighbours[4][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
    for (int row = 0; row < height_; ++row) {
        for (int col = 0; col < width_; ++col) {
            if (!area.inside({row, col})) {
                scratch_[index(row, col)] = 0.0;
                continue;
            }
            const double here = levels_[index(row, col)];
            double exchanged = 0.0;
            for (const auto& d : neighbours) {
                const Cell n{row + d[0], col + d[1]};
                if (area.inside(n) && n.row < height_ && n.col < width_) {
                    exchanged += levels_[index(n.row, n.col)] - here;
                }
            }
            scratch_[index(row, col)] = (here + params.diffusion * exchanged) * (1.0 - params.evaporation);
        }
    }
    levels_.swap(scratch_);
}

double PheromoneField::at(Cell cell) const {
    if (cell.row < 0 || cell.col < 0 || cell.row >= height_ || cell.col >= width_) {
        return 0.0;
    }
    return levels_[static_cast<std::size_t>(cell.row) * width_ + cell.col];
}

void PheromoneField::set(Cell cell, double level) {
    if (cell.row >= 0 && cell.col >= 0 && cell.row < height_ && cell.col < width_) {
        levels_[static_cast<std::size_t>(cell.row) * width_ + cell.col] = level;
    }
}

double PheromoneField::total() const {
    return std::accumulate(levels_.begin(), levels_.end(), 0.0);
}

}  // namespace swarm::core
