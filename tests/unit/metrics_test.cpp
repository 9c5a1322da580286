#include "swarm/core/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "test_support.hpp"

using namespace swarm::core;

TEST(Metrics, TwoSymmetricRobotsShareTheAreaEquallyForMaximumEntropy) {
    const AreaGrid grid(10, 10, 1);
    const std::vector<Vec2> robots = {{2.5, 5.0}, {7.5, 5.0}};
    const PlacementMetrics m = measurePlacement(grid, robots, 20.0);
    EXPECT_EQ(m.areaCells, 100);
    EXPECT_EQ(m.coveredCells, 100);
    EXPECT_DOUBLE_EQ(m.coverageRate, 1.0);
    EXPECT_NEAR(m.entropy, std::log(2.0), 1e-12);
    EXPECT_NEAR(m.entropyNormalized, 1.0, 1e-12);
    EXPECT_DOUBLE_EQ(m.nearestNeighbourMean, 5.0);
    EXPECT_DOUBLE_EQ(m.nearestNeighbourCv, 0.0);
    EXPECT_EQ(m.robotsPerLevel, (std::vector<int>{0, 2}));
}

TEST(Metrics, CoverageCountsCellCentresWithinTheRadius) {
    const AreaGrid grid(10, 10, 1);
    const std::vector<Vec2> robots = {{5.0, 5.0}};
    const PlacementMetrics m = measurePlacement(grid, robots, 1.0);
    EXPECT_EQ(m.coveredCells, 4);  // the four centres at 0.707; the next ring is at 1.58
    EXPECT_DOUBLE_EQ(m.coverageRate, 0.04);
    EXPECT_DOUBLE_EQ(m.entropy, 0.0);
    EXPECT_DOUBLE_EQ(m.entropyNormalized, 0.0);
}

TEST(Metrics, OnlyInsideCellsCountAndRobotsAreBinnedByLevel) {
    AreaGrid grid = swarm::test::gridWithRect(10, 10, 0, 0, 9, 4);  // left half inside, level 1
    for (int r = 0; r < 10; ++r) {
        grid.setLevel({r, 4}, 2);
    }
    const std::vector<Vec2> robots = {{4.5, 5.0}, {8.0, 5.0}, {1.0, 1.0}};
    const PlacementMetrics m = measurePlacement(grid, robots, 100.0);
    EXPECT_EQ(m.areaCells, 50);
    EXPECT_EQ(m.coveredCells, 50);
    EXPECT_EQ(m.robotsPerLevel, (std::vector<int>{1, 1, 1}));
}

TEST(Metrics, UnevenSpacingRaisesTheCoefficientOfVariation) {
    const AreaGrid grid(40, 10, 1);
    const std::vector<Vec2> even = {{5, 5}, {15, 5}, {25, 5}, {35, 5}};
    const std::vector<Vec2> uneven = {{5, 5}, {7, 5}, {25, 5}, {35, 5}};
    EXPECT_DOUBLE_EQ(measurePlacement(grid, even, 5).nearestNeighbourCv, 0.0);
    const PlacementMetrics m = measurePlacement(grid, uneven, 5);
    // Nearest distances 2, 2, 10, 10: mean 6, std 4.
    EXPECT_DOUBLE_EQ(m.nearestNeighbourMean, 6.0);
    EXPECT_NEAR(m.nearestNeighbourCv, 4.0 / 6.0, 1e-12);
    EXPECT_LT(m.entropyNormalized, measurePlacement(grid, even, 5).entropyNormalized);
}
