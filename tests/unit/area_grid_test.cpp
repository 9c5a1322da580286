#include "swarm/core/area_grid.hpp"

#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "swarm/core/rng.hpp"
#include "swarm/schedule/schedule.hpp"
#include "test_support.hpp"

using namespace swarm::core;

TEST(AreaGrid, CellCoversHalfOpenUnitSquareWithXAlongColumns) {
    EXPECT_EQ(AreaGrid::cellAt({0.5, 0.5}), (Cell{0, 0}));
    EXPECT_EQ(AreaGrid::cellAt({3.99, 1.0}), (Cell{1, 3}));
    EXPECT_EQ(AreaGrid::cellAt({-0.1, 2.5}), (Cell{2, -1}));
    EXPECT_EQ(AreaGrid::centre({2, 5}), Vec2(5.5, 2.5));
}

TEST(AreaGrid, CountsInsideCellsAsLevelsChange) {
    AreaGrid grid(4, 3);
    EXPECT_EQ(grid.insideCount(), 0);
    grid.setLevel({1, 1}, 2);
    grid.setLevel({1, 2}, 1);
    EXPECT_EQ(grid.insideCount(), 2);
    grid.setLevel({1, 1}, 3);
    EXPECT_EQ(grid.insideCount(), 2);
    grid.setLevel({1, 2}, 0);
    EXPECT_EQ(grid.insideCount(), 1);
    EXPECT_EQ(grid.maxLevel(), 3);
}

TEST(AreaGrid, EverythingBeyondTheEdgeIsOutside) {
    const AreaGrid grid(3, 3, 1);
    EXPECT_TRUE(grid.insideAt({0.1, 0.1}));
    EXPECT_FALSE(grid.insideAt({-0.1, 1.0}));
    EXPECT_FALSE(grid.insideAt({1.0, 3.0}));
    EXPECT_EQ(grid.level({5, 5}), 0);
}

TEST(AreaGrid, NearestInsideCellIsTheClosestCentre) {
    const AreaGrid grid = swarm::test::gridWithRect(20, 20, 5, 5, 9, 9);
    EXPECT_EQ(grid.nearestInside({1.0, 7.3}), (Cell{7, 5}));
    EXPECT_EQ(grid.nearestInside({30.0, 30.0}), (Cell{9, 9}));
    EXPECT_EQ(grid.nearestInside({7.5, 7.5}), (Cell{7, 7}));
    EXPECT_FALSE(AreaGrid(5, 5).nearestInside({1, 1}).has_value());
}

TEST(AreaGrid, AChangeConcernsARobotWhenAChangedCellsCentreIsWithinItsRange) {
    const std::vector<Cell> changed = {{10, 10}, {40, 40}};  // centres (10.5, 10.5) and (40.5, 40.5)
    EXPECT_TRUE(swarm::core::changedWithin(changed, {10.5, 15.5}, 5.0)) << "exactly at the range";
    EXPECT_FALSE(swarm::core::changedWithin(changed, {10.5, 15.6}, 5.0));
    EXPECT_TRUE(swarm::core::changedWithin(changed, {40.5, 36.0}, 5.0));
    EXPECT_FALSE(swarm::core::changedWithin({}, {10.5, 10.5}, 5.0));
}

TEST(InsideCellRanks, TheKthIsTheKthInsideCellInRowMajorOrder) {
    Rng rng(5, 0);
    for (const auto& [width, height] : {std::pair{1, 1}, {63, 2}, {64, 3}, {65, 65}, {130, 7}}) {
        AreaGrid grid(width, height);
        std::vector<Cell> listed;
        for (int r = 0; r < height; ++r) {
            for (int c = 0; c < width; ++c) {
                if (rng.uniform01() < 0.4) {
                    grid.setLevel({r, c}, static_cast<AreaGrid::Level>(1 + rng.below(3)));
                    listed.push_back({r, c});
                }
            }
        }
        const InsideCellRanks ranks(grid);
        ASSERT_EQ(ranks.count(), listed.size());
        ASSERT_EQ(ranks.count(), static_cast<std::size_t>(grid.insideCount()));
        for (std::size_t k = 0; k < listed.size(); ++k) {
            ASSERT_EQ(ranks.at(k), listed[k]) << width << " x " << height << ", rank " << k;
        }
        EXPECT_EQ(ranks.at(listed.size()), std::nullopt);
    }
}

TEST(InsideCellRanks, AMapWithNoInsideCellHasNoneToGiveAndNoPointIsDrawnInside) {
    const AreaGrid outside(10, 10);
    const InsideCellRanks ranks(outside);
    EXPECT_EQ(ranks.count(), 0u);
    EXPECT_EQ(ranks.at(0), std::nullopt);
    Rng rng(1, 0);
    EXPECT_EQ(swarm::schedule::randomInsidePoint(ranks, rng), swarm::core::Vec2(0.0, 0.0))
        << "the corner, documented: loadPgm and the agent refuse such a map before any robot is placed";
}
