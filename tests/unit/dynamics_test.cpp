#include "swarm/core/dynamics.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace swarm::core;

namespace {
AreaGrid blockWithHole() {
    AreaGrid grid = swarm::test::gridWithRect(12, 12, 2, 2, 9, 9);
    grid.setLevel({5, 5}, 0);  // an enclosed hole: an obstacle
    return grid;
}
}  // namespace

TEST(Dynamics, EnclosedHolesAreNotExterior) {
    const AreaGrid grid = blockWithHole();
    const auto exterior = exteriorMask(grid);
    EXPECT_TRUE(exterior[grid.index({0, 0})]);
    EXPECT_TRUE(exterior[grid.index({1, 5})]);
    EXPECT_FALSE(exterior[grid.index({5, 5})]);
    EXPECT_FALSE(exterior[grid.index({4, 4})]);
}

TEST(Dynamics, CertainGrowthAddsExactlyTheFourNeighbourRingAndSparesObstacles) {
    AreaGrid grid = blockWithHole();
    Rng rng(1, 0);
    const int before = grid.insideCount();
    const auto changed = spreadArea(grid, 1.0, 0.0, rng);
    EXPECT_EQ(changed.size(), 32u);  // 8 cells on each side of the 8x8 block
    EXPECT_EQ(grid.insideCount(), before + 32);
    EXPECT_TRUE(grid.inside({1, 2}));
    EXPECT_FALSE(grid.inside({1, 1}));  // diagonal: not a four-neighbour
    EXPECT_FALSE(grid.inside({5, 5}));  // the obstacle stays
}

TEST(Dynamics, CertainShrinkRemovesTheOuterRingOnly) {
    AreaGrid grid = blockWithHole();
    Rng rng(1, 0);
    const auto changed = spreadArea(grid, 0.0, 1.0, rng);
    EXPECT_EQ(changed.size(), 28u);  // perimeter of an 8x8 block
    EXPECT_FALSE(grid.inside({2, 2}));
    EXPECT_TRUE(grid.inside({4, 5}));  // next to the obstacle, not to the exterior
}

TEST(Dynamics, GrowthTakesTheLevelOfTheAreaItSpreadsFrom) {
    AreaGrid grid = swarm::test::gridWithRect(5, 5, 2, 2, 2, 2, 3);
    Rng rng(1, 0);
    spreadArea(grid, 1.0, 0.0, rng);
    EXPECT_EQ(grid.level({1, 2}), 3);
}

TEST(Dynamics, HalfProbabilityGrowsAboutHalfTheRing) {
    AreaGrid grid = swarm::test::gridWithRect(200, 200, 50, 50, 149, 149);
    Rng rng(4, 0);
    const auto changed = spreadArea(grid, 0.5, 0.0, rng);
    EXPECT_NEAR(static_cast<double>(changed.size()), 200.0, 45.0);  // 400 candidates, sd 10
}
