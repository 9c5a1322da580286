#include "swarm/core/boundary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swarm::core {
namespace {

constexpr Cell kFourNeighbours[] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};

bool isBoundaryCell(const AreaGrid& grid, Cell cell) {
    if (grid.inside(cell)) {
        return false;
    }
    for (const Cell d : kFourNeighbours) {
        if (grid.inside({cell.row + d.row, cell.col + d.col})) {
            return true;
        }
    }
    return false;
}

// Buckets of 8 cells from 8 cells before the grid, so that the ring of points beyond its edge is inside.
constexpr double kBucketCells = 8;

}  // namespace

BoundaryField::BoundaryField() : index_(Vec2::Zero(), 1, 1, kBucketCells) {}

BoundaryField::BoundaryField(const AreaGrid& grid)
    : index_(Vec2(-kBucketCells, -kBucketCells), grid.width() + 3 * kBucketCells,
             grid.height() + 3 * kBucketCells, kBucketCells) {
    // The ring of cells just beyond the edge can hold boundary points too.
    for (int r = -1; r <= grid.height(); ++r) {
        for (int c = -1; c <= grid.width(); ++c) {
            if (isBoundaryCell(grid, {r, c})) {
                points_.push_back(AreaGrid::centre({r, c}));
            }
        }
    }
    index_.rebuild(points_);
}

std::optional<BoundaryHit> BoundaryField::nearestWithin(const Vec2& pos, double radiusCells) const {
    if (points_.empty() || !pos.allFinite() || !(radiusCells >= 0)) {
        return std::nullopt;
    }
    std::optional<std::uint32_t> best;
    double bestSq = std::numeric_limits<double>::infinity();
    index_.forEachWithin(pos, radiusCells, [&](std::uint32_t i, const Vec2& point) {
        const double dSq = (point - pos).squaredNorm();
        if (dSq < bestSq) {
            bestSq = dSq;
            best = i;
        }
    });
    if (!best) {
        return std::nullopt;
    }
    return BoundaryHit{points_[*best], std::sqrt(bestSq)};
}

}  // namespace swarm::core
