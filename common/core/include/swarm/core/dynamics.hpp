#pragma once
/// The dynamic area of Sec. 3.3: the area grows (or shrinks) by random spreading at its boundary.

#include <vector>

#include "swarm/core/area_grid.hpp"
#include "swarm/core/rng.hpp"

namespace swarm::core {

/// Cells outside the area that are connected (4-neighbour) to the grid's edge through outside cells.
/// Outside cells that are not exterior are enclosed holes: obstacles, which never grow over.
std::vector<bool> exteriorMask(const AreaGrid& grid);

/// One spreading step. Every exterior cell 4-adjacent to the area joins it with probability
/// `growProbability` (taking the highest level among its inside neighbours); every inside cell
/// 4-adjacent to an exterior cell leaves it with probability `shrinkProbability`. Decisions are
/// taken on the area as it was before the step. Returns the cells that changed.
std::vector<Cell> spreadArea(AreaGrid& grid, double growProbability, double shrinkProbability, Rng& rng);

}  // namespace swarm::core
