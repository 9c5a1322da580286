#include "swarm/core/metrics.hpp"

#include <cmath>
#include <limits>

#include "swarm/core/spatial_index.hpp"

namespace swarm::core {
namespace {

void measureCoverage(const AreaGrid& grid, std::span<const Vec2> robots, double rCov, PlacementMetrics& out) {
    // Each inside cell within r_cov of a robot is covered, and credited to its nearest robot (C_i).
    constexpr float kUncovered = std::numeric_limits<float>::infinity();
    std::vector<float> bestSq(static_cast<std::size_t>(grid.width()) * grid.height(), kUncovered);
    std::vector<int> owner(bestSq.size(), -1);
    const double rSq = rCov * rCov;
    for (std::size_t i = 0; i < robots.size(); ++i) {
        const Vec2& p = robots[i];
        const int r0 = std::max(0, static_cast<int>(std::floor(p.y() - rCov)));
        const int r1 = std::min(grid.height() - 1, static_cast<int>(std::floor(p.y() + rCov)));
        const int c0 = std::max(0, static_cast<int>(std::floor(p.x() - rCov)));
        const int c1 = std::min(grid.width() - 1, static_cast<int>(std::floor(p.x() + rCov)));
        for (int r = r0; r <= r1; ++r) {
            for (int c = c0; c <= c1; ++c) {
                const double dSq = (AreaGrid::centre({r, c}) - p).squaredNorm();
                const std::size_t k = grid.index({r, c});
                if (dSq <= rSq && dSq < bestSq[k] && grid.levels()[k] > 0) {
                    bestSq[k] = static_cast<float>(dSq);
                    owner[k] = static_cast<int>(i);
                }
            }
        }
    }
    std::vector<int> share(robots.size(), 0);
    for (const int o : owner) {
        if (o >= 0) {
            ++share[o];
            ++out.coveredCells;
        }
    }
    out.areaCells = grid.insideCount();
    out.coverageRate = out.areaCells > 0 ? static_cast<double>(out.coveredCells) / out.areaCells : 0.0;
    if (out.coveredCells > 0) {
        for (const int s : share) {
            if (s > 0) {
                const double beta = static_cast<double>(s) / out.coveredCells;  // Eq. 17
                out.entropy += beta * std::log(1.0 / beta);                     // Eq. 16
            }
        }
    }
    out.entropyNormalized =
        robots.size() > 1 ? out.entropy / std::log(static_cast<double>(robots.size())) : 0.0;
}

void measureSpacing(std::span<const Vec2> robots, PlacementMetrics& out) {
    if (robots.size() < 2) {
        return;
    }
    const SpatialIndex index = SpatialIndex::over(robots);
    double sum = 0.0;
    double sumSq = 0.0;
    for (std::size_t i = 0; i < robots.size(); ++i) {
        const double d = std::sqrt(index.nearestOtherSquared(static_cast<std::uint32_t>(i)));
        sum += d;
        sumSq += d * d;
    }
    const double n = static_cast<double>(robots.size());
    out.nearestNeighbourMean = sum / n;
    const double variance = std::max(0.0, sumSq / n - out.nearestNeighbourMean * out.nearestNeighbourMean);
    out.nearestNeighbourCv =
        out.nearestNeighbourMean > 0 ? std::sqrt(variance) / out.nearestNeighbourMean : 0.0;
}

}  // namespace

PlacementMetrics measurePlacement(const AreaGrid& grid, std::span<const Vec2> robots, double rCovCells) {
    PlacementMetrics out;
    measureCoverage(grid, robots, rCovCells, out);
    measureSpacing(robots, out);
    out.robotsPerLevel.assign(static_cast<std::size_t>(grid.maxLevel()) + 1, 0);
    for (const Vec2& p : robots) {
        const auto level = grid.levelAt(p);
        if (level >= out.robotsPerLevel.size()) {
            out.robotsPerLevel.resize(level + 1, 0);
        }
        ++out.robotsPerLevel[level];
    }
    return out;
}

}  // namespace swarm::core
