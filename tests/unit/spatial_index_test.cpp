#include "swarm/core/spatial_index.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <vector>

#include "swarm/core/rng.hpp"

using namespace swarm::core;

TEST(SpatialIndex, RadiusQueryFindsExactlyTheBruteForceSet) {
    Rng rng(11, 0);
    std::vector<Vec2> positions;
    for (int i = 0; i < 500; ++i) {
        positions.emplace_back(rng.uniform(-5, 105), rng.uniform(-5, 105));  // some beyond the edge
    }
    SpatialIndex index(Vec2::Zero(), 100, 100, 20);
    index.rebuild(positions);
    for (int q = 0; q < 200; ++q) {
        const Vec2 centre(rng.uniform(0, 100), rng.uniform(0, 100));
        const double radius = rng.uniform(1, 30);
        std::vector<std::uint32_t> found;
        index.forEachWithin(centre, radius, [&](std::uint32_t i, const Vec2& position) {
            EXPECT_EQ(position, positions[i]);
            found.push_back(i);
        });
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

double bruteForceNearestSquared(const std::vector<Vec2>& positions, std::size_t i) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < positions.size(); ++j) {
        if (j != i) {
            best = std::min(best, (positions[i] - positions[j]).squaredNorm());
        }
    }
    return best;
}

TEST(SpatialIndex, ABucketFarSmallerThanTheGridGrowsAndQueriesStillFindWhatIsThere) {
    // A perception range of 1e-300 cells once asked for 1e302 buckets a side (bench/fuzz.sh).
    const std::vector<Vec2> positions{{10, 10}, {10, 10.5}, {90, 90}};
    SpatialIndex index(Vec2::Zero(), 100, 100, 1e-300);
    index.rebuild(positions);
    std::vector<std::uint32_t> found;
    index.forEachWithin({10, 10}, 1.0, [&](std::uint32_t i, const Vec2&) { found.push_back(i); });
    std::sort(found.begin(), found.end());
    EXPECT_EQ(found, (std::vector<std::uint32_t>{0, 1}));
}

TEST(SpatialIndex, NearestOtherEqualsTheBruteForceMinimumBitForBit) {
    Rng rng(12, 0);
    std::vector<Vec2> positions;
    for (int i = 0; i < 400; ++i) {
        positions.emplace_back(rng.uniform(0, 300), rng.uniform(0, 40));  // sparse and wide
    }
    for (int i = 0; i < 400; ++i) {
        positions.emplace_back(rng.uniform(10, 12), rng.uniform(10, 12));  // and a dense clump
    }
    positions.push_back(positions[5]);  // two on one point: nearest at 0
    const SpatialIndex index = SpatialIndex::over(positions);
    for (std::uint32_t i = 0; i < positions.size(); ++i) {
        ASSERT_EQ(index.nearestOtherSquared(i), bruteForceNearestSquared(positions, i)) << "item " << i;
    }
}

TEST(SpatialIndex, NearestOtherSearchesEverythingWhenPositionsLieBeyondTheEdge) {
    std::vector<Vec2> positions{{5, 5}, {-400, 5}, {5, 900}, {95, 95}};
    SpatialIndex index(Vec2::Zero(), 100, 100, 10);
    index.rebuild(positions);
    for (std::uint32_t i = 0; i < positions.size(); ++i) {
        ASSERT_EQ(index.nearestOtherSquared(i), bruteForceNearestSquared(positions, i)) << "item " << i;
    }
}

TEST(SpatialIndex, NearestOtherOfALoneItemIsInfinitelyFar) {
    const std::vector<Vec2> positions{{3, 4}};
    const SpatialIndex index = SpatialIndex::over(positions);
    EXPECT_EQ(index.nearestOtherSquared(0), std::numeric_limits<double>::infinity());
}
