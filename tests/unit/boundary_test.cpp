#include "swarm/core/boundary.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "swarm/core/rng.hpp"
#include "test_support.hpp"

using namespace swarm::core;

namespace {
bool hasPoint(const BoundaryField& field, Vec2 p) {
    return std::any_of(field.points().begin(), field.points().end(),
                       [&](const Vec2& q) { return (q - p).norm() < 1e-9; });
}
}  // namespace

TEST(Boundary, SquareAreaHasTheFourNeighbourRingOutsideIt) {
    // 3x3 inside block in a 7x7 grid: the boundary is the 12 outside cells sharing an edge with it
    // (Definition 5), not the 4 diagonal corners.
    const BoundaryField field(swarm::test::gridWithRect(7, 7, 2, 2, 4, 4));
    EXPECT_EQ(field.points().size(), 12u);
    EXPECT_TRUE(hasPoint(field, AreaGrid::centre({1, 2})));
    EXPECT_TRUE(hasPoint(field, AreaGrid::centre({3, 5})));
    EXPECT_FALSE(hasPoint(field, AreaGrid::centre({1, 1})));  // diagonal corner
    EXPECT_FALSE(hasPoint(field, AreaGrid::centre({3, 3})));  // inside
}

TEST(Boundary, AreaTouchingTheGridEdgeIsClosedBeyondTheEdge) {
    const BoundaryField field(AreaGrid(2, 1, 1));
    // Cells (-1,0), (-1,1), (1,0), (1,1), (0,-1), (0,2).
    EXPECT_EQ(field.points().size(), 6u);
    EXPECT_TRUE(hasPoint(field, Vec2(0.5, -0.5)));
    EXPECT_TRUE(hasPoint(field, Vec2(2.5, 0.5)));
}

TEST(Boundary, ObstacleHoleIsRingedByBoundaryPoints) {
    AreaGrid grid(9, 9, 1);
    grid.setLevel({4, 4}, 0);
    const BoundaryField field(grid);
    EXPECT_TRUE(hasPoint(field, AreaGrid::centre({4, 4})));
}

TEST(Boundary, NearestWithinARadiusMatchesBruteForceEverywhere) {
    AreaGrid grid = swarm::test::gridWithRect(40, 30, 3, 4, 25, 33);
    for (int r = 10; r < 14; ++r) {
        for (int c = 12; c < 20; ++c) {
            grid.setLevel({r, c}, 0);
        }
    }
    const BoundaryField field(grid);
    Rng rng(9, 0);
    for (int i = 0; i < 2000; ++i) {
        const Vec2 p(rng.uniform(-20, 60), rng.uniform(-20, 50));
        double best = std::numeric_limits<double>::infinity();
        for (const Vec2& q : field.points()) {
            best = std::min(best, (q - p).norm());
        }
        const double radius = rng.uniform(0, 12);
        const auto hit = field.nearestWithin(p, radius);
        ASSERT_EQ(hit.has_value(), best <= radius) << "at " << p.transpose() << " within " << radius;
        if (hit) {
            ASSERT_NEAR(hit->distance, best, 1e-12) << "at " << p.transpose();
            ASSERT_NEAR((hit->point - p).norm(), best, 1e-12);
        }
        const auto anywhere = field.nearestWithin(p, std::numeric_limits<double>::infinity());
        ASSERT_TRUE(anywhere.has_value());
        ASSERT_NEAR(anywhere->distance, best, 1e-12) << "at " << p.transpose();
    }
}

TEST(Boundary, NearestWithinRefusesPositionsAndRadiiThatAreNotNumbers) {
    const BoundaryField field(AreaGrid(5, 5, 1));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(field.nearestWithin(Vec2(nan, 1), 3).has_value());
    EXPECT_FALSE(field.nearestWithin(Vec2(1, 1), nan).has_value());
    EXPECT_FALSE(field.nearestWithin(Vec2(1, 1), -1).has_value());
    EXPECT_FALSE(field.nearestWithin(Vec2(1e300, -1e300), 3).has_value());
    EXPECT_TRUE(field.nearestWithin(Vec2(1e6, 2), std::numeric_limits<double>::infinity()).has_value());
}
