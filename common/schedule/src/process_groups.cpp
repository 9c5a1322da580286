#include "swarm/schedule/process_groups.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace swarm::schedule {

namespace {

/// The position of cell (x, y) along the Hilbert curve that fills an n x n grid (n a power of two).
std::uint64_t hilbertIndex(std::uint64_t n, std::uint64_t x, std::uint64_t y) {
    std::uint64_t d = 0;
    for (std::uint64_t s = n / 2; s > 0; s /= 2) {
        const std::uint64_t rx = (x & s) > 0 ? 1 : 0;
        const std::uint64_t ry = (y & s) > 0 ? 1 : 0;
        d += s * s * ((3 * rx) ^ ry);
        // Turn the quadrant so that the curve's pieces join end to end.
        if (ry == 0) {
            if (rx == 1) {
                x = n - 1 - x;
                y = n - 1 - y;
            }
            std::swap(x, y);
        }
    }
    return d;
}

std::uint64_t cellOf(double v) {
    return v > 0.0 ? static_cast<std::uint64_t>(std::floor(v)) : 0;
}

}  // namespace

std::vector<std::vector<std::uint32_t>> groupsByStart(std::span<const core::Vec2> starts, int perGroup) {
    std::uint64_t extent = 1;
    for (const core::Vec2& p : starts) {
        extent = std::max({extent, cellOf(p.x()) + 1, cellOf(p.y()) + 1});
    }
    std::uint64_t n = 1;
    while (n < extent) {
        n *= 2;
    }
    std::vector<std::pair<std::uint64_t, std::uint32_t>> order;
    order.reserve(starts.size());
    for (std::uint32_t id = 0; id < starts.size(); ++id) {
        order.emplace_back(hilbertIndex(n, cellOf(starts[id].x()), cellOf(starts[id].y())), id);
    }
    std::sort(order.begin(), order.end());
    std::vector<std::vector<std::uint32_t>> groups;
    const std::size_t size = static_cast<std::size_t>(std::max(perGroup, 1));
    for (std::size_t at = 0; at < order.size(); at += size) {
        std::vector<std::uint32_t>& group = groups.emplace_back();
        for (std::size_t i = at; i < std::min(order.size(), at + size); ++i) {
            group.push_back(order[i].second);
        }
        std::sort(group.begin(), group.end());
    }
    return groups;
}

}  // namespace swarm::schedule
