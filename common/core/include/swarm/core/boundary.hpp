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
#include "swarm/core/spatial_index.hpp"

namespace swarm::core {

struct BoundaryHit {
    Vec2 point;
    double distance = 0.0;
};

class BoundaryField {
  public:
    BoundaryField();
    explicit BoundaryField(const AreaGrid& grid);

    const std::vector<Vec2>& points() const { return points_; }

    /// The boundary point nearest to `pos` (cells), exact, when it is within `radiusCells` of it; nothing
    /// when no boundary point is that close. Of points equally near, the first in bucket order (rows of
    /// buckets from the top, then points in index order), whatever the radius. Safe to call from several
    /// threads at once: it only reads. Costs O(points within radius + buckets the radius spans).
    std::optional<BoundaryHit> nearestWithin(const Vec2& pos, double radiusCells) const;

  private:
    std::vector<Vec2> points_;
    SpatialIndex index_;  // of points_, in buckets of 8 cells from (-8, -8)
};

}  // namespace swarm::core
