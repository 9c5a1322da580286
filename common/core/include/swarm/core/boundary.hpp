#pragma once
/// Boundary points of the area (Definition 5) and nearest-boundary-point queries.
///
/// A boundary point is the centre of a cell that is NOT in the area (outside, obstacle, or beyond the
/// grid's edge) and has at least one of its four neighbours (Definition 4) inside the area. Obstacle
/// holes therefore have boundary points all around them, and an area touching the grid's edge is
/// closed by points just beyond the edge.

#include <cstdint>
#include <optional>
#include <vector>

#include "swarm/core/area_grid.hpp"

namespace swarm::core {

struct BoundaryHit {
    Vec2 point;
    double distance = 0.0;
};

class BoundaryField {
  public:
    BoundaryField() = default;
    explicit BoundaryField(const AreaGrid& grid);

    const std::vector<Vec2>& points() const { return points_; }

    /// The boundary point nearest to `pos`, exact, or nothing when the area has no boundary.
    /// Not thread-safe: it fills a per-cell cache as it is asked.
    std::optional<BoundaryHit> nearest(const Vec2& pos) const;

  private:
    std::optional<BoundaryHit> nearestBySearch(const Vec2& pos) const;
    const std::vector<std::uint32_t>& candidatesFor(Cell cell) const;
    int bucketIndex(int bx, int by) const { return by * bucketCols_ + bx; }

    std::vector<Vec2> points_;
    // Points sorted into square buckets of kBucketCells cells (counting sort: start offsets + items).
    static constexpr int kBucketCells = 8;
    int originCells_ = 0;  // bucket grid starts at (-originCells_, -originCells_)
    int bucketCols_ = 0;
    int bucketRows_ = 0;
    std::vector<std::uint32_t> bucketStart_;
    std::vector<std::uint32_t> bucketItems_;
    // For each grid cell, the few points that can be nearest to SOME position in that cell.
    int gridWidth_ = 0;
    int gridHeight_ = 0;
    mutable std::vector<std::vector<std::uint32_t>> candidates_;
    mutable std::vector<bool> candidatesReady_;
};

}  // namespace swarm::core
