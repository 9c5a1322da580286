#pragma once
/// Measures of a placement: coverage rate, coverage entropy (Eq. 16–17), nearest-neighbour spacing,
/// robots per density level. Pure functions of the area and the robots' positions.

#include <span>
#include <vector>

#include "swarm/core/area_grid.hpp"

namespace swarm::core {

struct PlacementMetrics {
    int areaCells = 0;          ///< cells inside the area
    int coveredCells = 0;       ///< inside cells whose centre is within r_cov of a robot
    double coverageRate = 0.0;  ///< coveredCells / areaCells, in [0, 1]
    /// Eq. 16 with C_i = the inside cells robot i covers and is the nearest robot to (its share of the
    /// covered area), natural log. Equals ln n when every robot covers the same share.
    double entropy = 0.0;
    double entropyNormalized = 0.0;     ///< entropy / ln n, in [0, 1]; 0 when n < 2
    double nearestNeighbourMean = 0.0;  ///< mean distance to the nearest other robot, cells
    double nearestNeighbourCv = 0.0;    ///< its coefficient of variation (std / mean)
    /// robotsPerLevel[k]: robots standing on a cell of density level k (k = 0: outside the area).
    std::vector<int> robotsPerLevel;
};

/// Measures `robots` on `grid` with coverage radius `rCovCells`, on up to `threads` threads; the same
/// result, bit for bit, on any number of them.
PlacementMetrics measurePlacement(const AreaGrid& grid, std::span<const Vec2> robots, double rCovCells,
                                  int threads = 1);

}  // namespace swarm::core
