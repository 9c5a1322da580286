#include "swarm/core/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "swarm/core/rng.hpp"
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

namespace {

/// The metrics' definition, written the plain way: every robot's disc over one full-grid array, the first
/// nearest robot owning a cell (distances kept as float, as the measure keeps them).
PlacementMetrics bruteForceCoverage(const AreaGrid& grid, const std::vector<Vec2>& robots, double rCov) {
    std::vector<float> bestSq(static_cast<std::size_t>(grid.width()) * grid.height(), INFINITY);
    std::vector<int> owner(bestSq.size(), -1);
    for (std::size_t i = 0; i < robots.size(); ++i) {
        for (int r = 0; r < grid.height(); ++r) {
            for (int c = 0; c < grid.width(); ++c) {
                const double dSq = (AreaGrid::centre({r, c}) - robots[i]).squaredNorm();
                const std::size_t k = grid.index({r, c});
                if (dSq <= rCov * rCov && dSq < bestSq[k] && grid.levels()[k] > 0) {
                    bestSq[k] = static_cast<float>(dSq);
                    owner[k] = static_cast<int>(i);
                }
            }
        }
    }
    PlacementMetrics out;
    std::vector<int> share(robots.size(), 0);
    for (const int o : owner) {
        if (o >= 0) {
            ++share[o];
            ++out.coveredCells;
        }
    }
    for (const int s : share) {
        if (s > 0) {
            const double beta = static_cast<double>(s) / out.coveredCells;
            out.entropy += beta * std::log(1.0 / beta);
        }
    }
    return out;
}

}  // namespace

TEST(Metrics, BandsAndThreadsGiveThePlainDefinitionBitForBit) {
    // Taller than several bands, with a hole, robots on band edges, in clumps and beyond the grid.
    AreaGrid grid = swarm::test::gridWithRect(150, 230, 2, 3, 225, 146);
    for (int r = 60; r < 70; ++r) {
        for (int c = 40; c < 90; ++c) {
            grid.setLevel({r, c}, 0);
        }
    }
    Rng rng(21, 0);
    std::vector<Vec2> robots;
    for (int i = 0; i < 500; ++i) {
        robots.emplace_back(rng.uniform(-10, 160), rng.uniform(-10, 240));
    }
    for (int i = 0; i < 100; ++i) {
        robots.emplace_back(rng.uniform(70, 72), 64.0 + rng.uniform(-0.5, 0.5));  // across a band edge
    }
    robots.push_back(robots[3]);  // two robots on one point: the first owns their cells
    // Radii whose rows span fewer cells than the measure takes at once, and more, with every remainder.
    for (const double rCov : {0.7, 1.6, 2.5, 8.3}) {
        const PlacementMetrics plain = bruteForceCoverage(grid, robots, rCov);
        ASSERT_GT(plain.coveredCells, 0);
        for (const int threads : {1, 2, 3}) {
            const PlacementMetrics m = measurePlacement(grid, robots, rCov, threads);
            EXPECT_EQ(m.coveredCells, plain.coveredCells) << threads << " threads, r_cov " << rCov;
            EXPECT_EQ(m.entropy, plain.entropy) << threads << " threads, r_cov " << rCov;
            const PlacementMetrics one = measurePlacement(grid, robots, rCov, 1);
            EXPECT_EQ(m.nearestNeighbourMean, one.nearestNeighbourMean) << threads << " threads";
            EXPECT_EQ(m.nearestNeighbourCv, one.nearestNeighbourCv) << threads << " threads";
        }
    }
}

TEST(Metrics, OfTwoRobotsEquallyNearACellTheFirstOwnsIt) {
    // Robots 0 and 1 are exactly as near every cell of the column halfway between them; robot 2 crowds
    // robot 1 (no cell centre halfway between those two), so that the column's owner changes the entropy.
    // Robot 1 left or right of robot 0, shifted a cell at a time, at several radii: the column falls on every
    // place of robot 1's rows, where the measure takes cells four at a time and in the remainder after.
    const AreaGrid grid = swarm::test::gridWithRect(60, 40, 0, 0, 39, 59);
    for (const double rCov : {2.5, 5.0, 8.3}) {
        for (const double apart : {2.0, 4.0, -2.0, -4.0}) {
            for (int shift = 0; shift < 4; ++shift) {
                const Vec2 first(25.5 + shift, 20.5);
                const Vec2 second = first + Vec2(apart, 0);
                const std::vector<Vec2> robots{first, second, second + Vec2(apart > 0 ? 3.0 : -3.0, 0)};
                const PlacementMetrics plain = bruteForceCoverage(grid, robots, rCov);
                const PlacementMetrics m = measurePlacement(grid, robots, rCov);
                EXPECT_EQ(m.coveredCells, plain.coveredCells)
                    << "r_cov " << rCov << ", " << apart << ", " << shift;
                EXPECT_EQ(m.entropy, plain.entropy) << "r_cov " << rCov << ", " << apart << ", " << shift;
            }
        }
    }
}
