#include "swarm/core/spatial_index.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "swarm/core/rng.hpp"

using namespace swarm::core;

TEST(SpatialIndex, RadiusQueryFindsExactlyTheBruteForceSet) {
    Rng rng(11, 0);
    std::vector<Vec2> positions;
    for (int i = 0; i < 500; ++i) {
        positions.emplace_back(rng.uniform(-5, 105), rng.uniform(-5, 105));  // some beyond the edge
    }
    SpatialIndex index(100, 100, 20);
    index.rebuild(positions);
    for (int q = 0; q < 200; ++q) {
        const Vec2 centre(rng.uniform(0, 100), rng.uniform(0, 100));
        const double radius = rng.uniform(1, 30);
        std::vector<std::uint32_t> found;
        index.forEachWithin(centre, radius, [&](std::uint32_t i) { found.push_back(i); });
        std::vector<std::uint32_t> expected;
        for (std::uint32_t i = 0; i < positions.size(); ++i) {
            if ((positions[i] - centre).norm() <= radius) {
                expected.push_back(i);
            }
        }
        std::sort(found.begin(), found.end());
        ASSERT_EQ(found, expected);
    }
}
