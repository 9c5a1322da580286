#pragma once
/// BAPS's artificial pheromone (Na et al. 2021): a field over the area's cells that robots deposit into, that
/// diffuses between neighbouring cells and evaporates, and that repels robots, which so spread over the area.
/// One implementation for every driver. Units: cells, ticks, pheromone in deposits (one robot's per tick).

#include <vector>

#include "swarm/core/area_grid.hpp"

namespace swarm::core {

struct PheromoneParams {
    double depositPerTick = 1.0;  ///< laid by each robot on its cell each tick
    double evaporation = 0.05;    ///< ρ: the fraction of every cell's pheromone lost per tick, in [0, 1)
    double diffusion = 0.2;       ///< D: the fraction exchanged with each 4-neighbour per tick, in [0, 0.25]
};

class PheromoneField {
  public:
    /// An empty field over the cells of `area`.
    explicit PheromoneField(const AreaGrid& area);

    /// Lays `amount` on the cell at `pos`, when it is inside `area`.
    void deposit(const Vec2& pos, double amount, const AreaGrid& area);
    /// One tick: diffusion between inside 4-neighbours (nothing crosses the area's edge or enters an
    /// obstacle), then evaporation. Cells that left the area lose what they held.
    void step(const PheromoneParams& params, const AreaGrid& area);

    /// The pheromone on `cell`; 0 beyond the grid.
    double at(Cell cell) const;
    /// Puts `level` on `cell` (a copy of another's field, as a distributed run's agents keep the world's);
    /// nothing beyond the grid.
    void set(Cell cell, double level);
    int width() const { return width_; }
    int height() const { return height_; }
    /// All of it, summed over the cells.
    double total() const;

  private:
    int width_;
    int height_;
    std::vector<double> levels_;   // row-major
    std::vector<double> scratch_;  // the next tick's, during step()
};

}  // namespace swarm::core
