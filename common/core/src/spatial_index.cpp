#include "swarm/core/spatial_index.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swarm::core {
namespace {

// Beyond this many buckets a side, an index over a few far-flung positions would cost more to clear than
// to search; the bucket grows instead.
constexpr double kMostBucketsPerSide = 4096;

}  // namespace

SpatialIndex::SpatialIndex(const Vec2& origin, double width, double height, double bucketSize)
    : origin_(origin),
      // A bucket far smaller than the grid would make more buckets than there is memory (a perception range
      // of 1e-300 cells, found by bench/fuzz.sh): the bucket grows to keep within kMostBucketsPerSide.
      bucketSize_(std::max(bucketSize, std::max(width, height) / kMostBucketsPerSide)),
      inverseBucket_(1.0 / bucketSize_),
      cols_(std::max(1, static_cast<int>(std::ceil(width / bucketSize_)))),
      rows_(std::max(1, static_cast<int>(std::ceil(height / bucketSize_)))),
      start_(static_cast<std::size_t>(cols_) * rows_ + 1, 0) {}

SpatialIndex SpatialIndex::over(std::span<const Vec2> positions) {
    Vec2 low = Vec2::Zero();
    Vec2 high = Vec2::Zero();
    if (!positions.empty()) {
        low = positions.front();
        high = positions.front();
        for (const Vec2& p : positions) {
            low = low.cwiseMin(p);
            high = high.cwiseMax(p);
        }
    }
    const Vec2 extent = (high - low).cwiseMax(Vec2(1, 1));
    const double perItem =
        std::sqrt(extent.x() * extent.y() / static_cast<double>(std::max<std::size_t>(1, positions.size())));
    const double bucket =
        std::max({perItem, extent.x() / kMostBucketsPerSide, extent.y() / kMostBucketsPerSide});
    // One bucket of slack on the far side, so that the highest position is inside and not clamped in.
    SpatialIndex index(low, extent.x() + bucket, extent.y() + bucket, bucket);
    index.rebuild(positions);
    return index;
}

int SpatialIndex::bucketOf(double offset, int buckets) const {
    // Clamped as a double first, so that a coordinate far off the grid (or a query radius of infinity)
    // cannot overflow the int.
    const double bucket = std::floor(offset * inverseBucket_);
    return static_cast<int>(std::clamp(bucket, 0.0, static_cast<double>(buckets - 1)));
}

int SpatialIndex::bucketX(double x) const {
    return bucketOf(x - origin_.x(), cols_);
}

int SpatialIndex::bucketY(double y) const {
    return bucketOf(y - origin_.y(), rows_);
}

void SpatialIndex::rebuild(std::span<const Vec2> positions) {
    std::fill(start_.begin(), start_.end(), 0);
    slotOf_.resize(positions.size());
    anyBeyondEdge_ = false;
    const Vec2 far = origin_ + Vec2(cols_ * bucketSize_, rows_ * bucketSize_);
    for (std::size_t i = 0; i < positions.size(); ++i) {
        const Vec2& p = positions[i];
        anyBeyondEdge_ = anyBeyondEdge_ || !(p.x() >= origin_.x() && p.y() >= origin_.y() &&
                                             p.x() < far.x() && p.y() < far.y());
        slotOf_[i] = static_cast<std::uint32_t>(bucketY(p.y()) * cols_ + bucketX(p.x()));
        ++start_[slotOf_[i] + 1];
    }
    for (std::size_t b = 1; b < start_.size(); ++b) {
        start_[b] += start_[b - 1];
    }
    // Counting sort; items stay in increasing index order within a bucket.
    cursor_.assign(start_.begin(), start_.end() - 1);
    items_.resize(positions.size());
    sorted_.resize(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) {
        const std::uint32_t slot = cursor_[slotOf_[i]]++;
        items_[slot] = static_cast<std::uint32_t>(i);
        sorted_[slot] = positions[i];
        slotOf_[i] = slot;
    }
}

double SpatialIndex::nearestOtherSquared(std::uint32_t i) const {
    const std::uint32_t own = slotOf_[i];
    const Vec2& self = sorted_[own];
    const int cx = bucketX(self.x());
    const int cy = bucketY(self.y());
    double bestSq = std::numeric_limits<double>::infinity();
    const int lastRing = std::max(cols_, rows_);
    for (int ring = 0; ring <= lastRing; ++ring) {
        // Items in this ring or beyond are at least (ring - 1) buckets away from a position in its bucket.
        const double reach = (ring - 1) * bucketSize_;
        if (!anyBeyondEdge_ && ring > 0 && reach * reach >= bestSq) {
            break;
        }
        for (int by = std::max(0, cy - ring); by <= std::min(rows_ - 1, cy + ring); ++by) {
            const bool edgeRow = by == cy - ring || by == cy + ring;
            const int step = edgeRow ? 1 : 2 * ring;
            for (int bx = cx - ring; bx <= cx + ring; bx += step) {
                if (bx < 0 || bx >= cols_) {
                    continue;
                }
                const int b = by * cols_ + bx;
                for (std::uint32_t k = start_[b]; k < start_[b + 1]; ++k) {
                    if (k != own) {
                        bestSq = std::min(bestSq, (sorted_[k] - self).squaredNorm());
                    }
                }
            }
        }
    }
    return bestSq;
}

}  // namespace swarm::core
