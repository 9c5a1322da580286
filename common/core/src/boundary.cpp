#include "swarm/core/boundary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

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

int floorDiv(int a, int b) {
    return a >= 0 ? a / b : -((-a + b - 1) / b);
}

}  // namespace

BoundaryField::BoundaryField(const AreaGrid& grid) : gridWidth_(grid.width()), gridHeight_(grid.height()) {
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
    candidates_.resize(static_cast<std::size_t>(gridWidth_) * gridHeight_);
    candidatesReady_.assign(candidates_.size(), false);
}

std::optional<BoundaryHit> BoundaryField::nearestBySearch(const Vec2& pos) const {
    if (points_.empty()) {
        return std::nullopt;
    }
    const int cx = std::clamp(floorDiv(static_cast<int>(std::floor(pos.x())) + originCells_, kBucketCells), 0,
                              bucketCols_ - 1);
    const int cy = std::clamp(floorDiv(static_cast<int>(std::floor(pos.y())) + originCells_, kBucketCells), 0,
                              bucketRows_ - 1);
    // Positions far beyond the grid are clamped into it, so the ring bound below only holds for rings
    // past that offset; the extra rings make the search exhaustive in that case.
    const double clampOffset = std::max({0.0, -pos.x() - originCells_, pos.x() - (gridWidth_ + originCells_),
                                         -pos.y() - originCells_, pos.y() - (gridHeight_ + originCells_)});
    std::uint32_t best = 0;
    double bestSq = std::numeric_limits<double>::infinity();
    const int maxRing = std::max(bucketCols_, bucketRows_);
    for (int ring = 0; ring <= maxRing; ++ring) {
        const double bound = (ring - 1) * static_cast<double>(kBucketCells) - clampOffset;
        if (bound > 0 && bound * bound > bestSq) {
            break;
        }
        for (int by = cy - ring; by <= cy + ring; ++by) {
            if (by < 0 || by >= bucketRows_) {
                continue;
            }
            const bool edgeRow = (by == cy - ring || by == cy + ring);
            const int step = (edgeRow || ring == 0) ? 1 : 2 * ring;
            for (int bx = cx - ring; bx <= cx + ring; bx += step) {
                if (bx < 0 || bx >= bucketCols_) {
                    continue;
                }
                const int b = bucketIndex(bx, by);
                for (std::uint32_t k = bucketStart_[b]; k < bucketStart_[b + 1]; ++k) {
                    const double dSq = (points_[bucketItems_[k]] - pos).squaredNorm();
                    if (dSq < bestSq) {
                        bestSq = dSq;
                        best = bucketItems_[k];
                    }
                }
            }
        }
    }
    return BoundaryHit{points_[best], std::sqrt(bestSq)};
}

const std::vector<std::uint32_t>& BoundaryField::candidatesFor(Cell cell) const {
    const std::size_t idx = static_cast<std::size_t>(cell.row) * gridWidth_ + cell.col;
    if (!candidatesReady_[idx]) {
        // Any position in the cell is within half a diagonal of its centre, so the point nearest to
        // it is within (distance from the centre to its nearest point) + one diagonal of the centre.
        const Vec2 centre = AreaGrid::centre(cell);
        const double radius = nearestBySearch(centre)->distance + std::numbers::sqrt2 + 1e-9;
        const int x0 =
            floorDiv(static_cast<int>(std::floor(centre.x() - radius)) + originCells_, kBucketCells);
        const int x1 =
            floorDiv(static_cast<int>(std::floor(centre.x() + radius)) + originCells_, kBucketCells);
        const int y0 =
            floorDiv(static_cast<int>(std::floor(centre.y() - radius)) + originCells_, kBucketCells);
        const int y1 =
            floorDiv(static_cast<int>(std::floor(centre.y() + radius)) + originCells_, kBucketCells);
        auto& list = candidates_[idx];
        for (int by = std::max(0, y0); by <= std::min(bucketRows_ - 1, y1); ++by) {
            for (int bx = std::max(0, x0); bx <= std::min(bucketCols_ - 1, x1); ++bx) {
                const int b = bucketIndex(bx, by);
                for (std::uint32_t k = bucketStart_[b]; k < bucketStart_[b + 1]; ++k) {
                    if ((points_[bucketItems_[k]] - centre).norm() <= radius) {
                        list.push_back(bucketItems_[k]);
                    }
                }
            }
        }
        candidatesReady_[idx] = true;
    }
    return candidates_[cell.row * static_cast<std::size_t>(gridWidth_) + cell.col];
}

std::optional<BoundaryHit> BoundaryField::nearest(const Vec2& pos) const {
    if (points_.empty()) {
        return std::nullopt;
    }
    const Cell cell = AreaGrid::cellAt(pos);
    if (cell.row < 0 || cell.col < 0 || cell.row >= gridHeight_ || cell.col >= gridWidth_) {
        return nearestBySearch(pos);
    }
    std::uint32_t best = 0;
    double bestSq = std::numeric_limits<double>::infinity();
    for (const std::uint32_t i : candidatesFor(cell)) {
        const double dSq = (points_[i] - pos).squaredNorm();
        if (dSq < bestSq) {
            bestSq = dSq;
            best = i;
        }
    }
    return BoundaryHit{points_[best], std::sqrt(bestSq)};
}

}  // namespace swarm::core
