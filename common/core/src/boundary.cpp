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

}  // namespace

BoundaryField::BoundaryField(const AreaGrid& grid) {
    // The ring of cells just beyond the edge can hold boundary points too.
    for (int r = -1; r <= grid.height(); ++r) {
        for (int c = -1; c <= grid.width(); ++c) {
            if (isBoundaryCell(grid, {r, c})) {
                points_.push_back(AreaGrid::centre({r, c}));
            }
        }
    }
    originCells_ = kBucketCells;
    bucketCols_ = (grid.width() + 2 * kBucketCells) / kBucketCells + 1;
    bucketRows_ = (grid.height() + 2 * kBucketCells) / kBucketCells + 1;
    std::vector<int> bucketOf(points_.size());
    bucketStart_.assign(static_cast<std::size_t>(bucketCols_) * bucketRows_ + 1, 0);
    for (std::size_t i = 0; i < points_.size(); ++i) {
        const int bx = (static_cast<int>(std::floor(points_[i].x())) + originCells_) / kBucketCells;
        const int by = (static_cast<int>(std::floor(points_[i].y())) + originCells_) / kBucketCells;
        bucketOf[i] = bucketIndex(bx, by);
        ++bucketStart_[bucketOf[i] + 1];
    }
    for (std::size_t b = 1; b < bucketStart_.size(); ++b) {
        bucketStart_[b] += bucketStart_[b - 1];
    }
    bucketItems_.resize(points_.size());
    std::vector<std::uint32_t> fill(bucketStart_.begin(), bucketStart_.end() - 1);
    for (std::size_t i = 0; i < points_.size(); ++i) {
        bucketItems_[fill[bucketOf[i]]++] = static_cast<std::uint32_t>(i);
    }
}

int BoundaryField::bucketOf(double cells, int buckets) const {
    // Clamped as a double first, so that a position far off the grid cannot overflow the int. For a point
    // this is the bucket the constructor gave it: floor((x + o) / k) = (floor(x) + o) / k when x + o >= 0.
    const double bucket = std::floor((cells + originCells_) / kBucketCells);
    return static_cast<int>(std::clamp(bucket, 0.0, static_cast<double>(buckets - 1)));
}

std::optional<BoundaryHit> BoundaryField::nearestWithin(const Vec2& pos, double radiusCells) const {
    if (points_.empty() || !pos.allFinite() || !(radiusCells >= 0)) {
        return std::nullopt;
    }
    const double radiusSq = radiusCells * radiusCells;
    const int x0 = bucketOf(pos.x() - radiusCells, bucketCols_);
    const int x1 = bucketOf(pos.x() + radiusCells, bucketCols_);
    const int y0 = bucketOf(pos.y() - radiusCells, bucketRows_);
    const int y1 = bucketOf(pos.y() + radiusCells, bucketRows_);
    std::optional<std::uint32_t> best;
    double bestSq = std::numeric_limits<double>::infinity();
    for (int by = y0; by <= y1; ++by) {
        for (int bx = x0; bx <= x1; ++bx) {
            const int b = bucketIndex(bx, by);
            for (std::uint32_t k = bucketStart_[b]; k < bucketStart_[b + 1]; ++k) {
                const double dSq = (points_[bucketItems_[k]] - pos).squaredNorm();
                if (dSq < bestSq && dSq <= radiusSq) {
                    bestSq = dSq;
                    best = bucketItems_[k];
                }
            }
        }
    }
    if (!best) {
        return std::nullopt;
    }
    return BoundaryHit{points_[*best], std::sqrt(bestSq)};
}

}  // namespace swarm::core
