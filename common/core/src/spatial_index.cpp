#include "swarm/core/spatial_index.hpp"

#include <algorithm>
#include <cmath>

namespace swarm::core {

SpatialIndex::SpatialIndex(double width, double height, double bucketSize)
    : inverseBucket_(1.0 / bucketSize),
      cols_(std::max(1, static_cast<int>(std::ceil(width / bucketSize)))),
      rows_(std::max(1, static_cast<int>(std::ceil(height / bucketSize)))),
      start_(static_cast<std::size_t>(cols_) * rows_ + 1, 0) {}

int SpatialIndex::bucketX(double x) const {
    return std::clamp(static_cast<int>(std::floor(x * inverseBucket_)), 0, cols_ - 1);
}

int SpatialIndex::bucketY(double y) const {
    return std::clamp(static_cast<int>(std::floor(y * inverseBucket_)), 0, rows_ - 1);
}

void SpatialIndex::rebuild(std::span<const Vec2> positions) {
    positions_ = positions;
    std::fill(start_.begin(), start_.end(), 0);
    bucketOf_.resize(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) {
        bucketOf_[i] =
            static_cast<std::uint32_t>(bucketY(positions[i].y()) * cols_ + bucketX(positions[i].x()));
        ++start_[bucketOf_[i] + 1];
    }
    for (std::size_t b = 1; b < start_.size(); ++b) {
        start_[b] += start_[b - 1];
    }
    // Counting sort; items stay in increasing index order within a bucket.
    cursor_.assign(start_.begin(), start_.end() - 1);
    items_.resize(positions.size());
    for (std::size_t i = 0; i < positions.size(); ++i) {
        items_[cursor_[bucketOf_[i]]++] = static_cast<std::uint32_t>(i);
    }
}

}  // namespace swarm::core
