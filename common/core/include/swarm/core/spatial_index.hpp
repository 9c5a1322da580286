#pragma once
/// A uniform-grid spatial hash over robot positions: a radius query costs O(robots nearby), not O(n). It
/// keeps its own copy of the positions in bucket order, so that a query reads memory in sequence however the
/// items are numbered.

#include <cstdint>
#include <span>
#include <vector>

#include "swarm/core/area_grid.hpp"

namespace swarm::core {

class SpatialIndex {
  public:
    /// Buckets of `bucketSize` cells (or larger, to keep within 4096 a side) covering [origin, origin +
    /// (width, height)); positions beyond the edge fall into the nearest edge bucket, so they are still
    /// found.
    SpatialIndex(const Vec2& origin, double width, double height, double bucketSize);

    /// An index over `positions` (rebuilt), its buckets spanning their bounding box with about one position
    /// per bucket, for nearest-neighbour queries.
    static SpatialIndex over(std::span<const Vec2> positions);

    /// Re-buckets all positions (index i of the span is item i). O(n + buckets).
    void rebuild(std::span<const Vec2> positions);

    /// Calls visit(i, position of i) for every item within `radius` of `centre` (distance <= radius), bucket
    /// by bucket (row-major), in increasing order within a bucket.
    template <typename Visit>
    void forEachWithin(const Vec2& centre, double radius, Visit&& visit) const {
        const double rSq = radius * radius;
        const int x0 = bucketX(centre.x() - radius);
        const int x1 = bucketX(centre.x() + radius);
        const int y0 = bucketY(centre.y() - radius);
        const int y1 = bucketY(centre.y() + radius);
        for (int by = y0; by <= y1; ++by) {
            for (int bx = x0; bx <= x1; ++bx) {
                const int b = by * cols_ + bx;
                for (std::uint32_t k = start_[b]; k < start_[b + 1]; ++k) {
                    if ((sorted_[k] - centre).squaredNorm() <= rSq) {
                        visit(items_[k], sorted_[k]);
                    }
                }
            }
        }
    }

    /// The squared distance from item `i` to the nearest other item, computed as
    /// (positions[i] - positions[j]).squaredNorm() so that it equals a brute-force minimum bit for bit;
    /// infinity when there is no other item. O(items in the rings of buckets up to the nearest).
    double nearestOtherSquared(std::uint32_t i) const;

  private:
    int bucketOf(double offset, int buckets) const;
    int bucketX(double x) const;
    int bucketY(double y) const;

    Vec2 origin_;
    double bucketSize_;
    double inverseBucket_;
    int cols_;
    int rows_;
    bool anyBeyondEdge_ = false;  // then ring distances bound nothing, and a nearest search is exhaustive
    std::vector<std::uint32_t> start_;   // bucket b's items are at slots start_[b] .. start_[b + 1]
    std::vector<std::uint32_t> items_;   // per slot: the item
    std::vector<Vec2> sorted_;           // per slot: its position
    std::vector<std::uint32_t> slotOf_;  // per item: its slot (while sorting, its bucket)
    std::vector<std::uint32_t> cursor_;
};

}  // namespace swarm::core
