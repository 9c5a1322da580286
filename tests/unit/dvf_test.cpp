#include "swarm/core/dvf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "test_support.hpp"

using namespace swarm::core;

namespace {

struct Fixture {
    AreaGrid grid = AreaGrid(100, 100, 1);
    BoundaryField boundary{grid};
    DvfParams params;
    RobotParams robot;
    ForceLaw law{params};
    Rng rng{1, 0};

    ForceResult force(const Vec2& self, std::vector<Perceived> neighbours) {
        return computeForce(self, robot.perceptionCells, neighbours, grid, boundary, law, params,
                            robot.perceptionCells, rng);
    }
    /// What a robot at (50, 50) knows when it perceives `neighbours`.
    RobotView view(const std::vector<Perceived>& neighbours, bool surroundingsChanged = false) const {
        return RobotView{0, {50, 50}, neighbours, grid, boundary, surroundingsChanged};
    }
};

}  // namespace

TEST(DvfForce, TwoRobotsAloneDoNotRepelBecauseTheirDistanceIsTheMean) {
    Fixture f;
    const ForceResult r = f.force({50, 50}, {{1, {53, 50}}});
    EXPECT_DOUBLE_EQ(r.dAlpha, 3.0);  // Eq. 7 with one neighbour
    EXPECT_EQ(r.repellers, 0);        // Eq. 8 needs d < d_alpha
    EXPECT_EQ(r.force, Vec2::Zero());
}

TEST(DvfForce, NeighbourCloserThanTheMeanPushesWithTheLogLaw) {
    Fixture f;
    // Distances 3 and 7: d_alpha = 5; only the robot at 3 pushes, with log_0.6(3/5) = 1 exactly.
    const ForceResult r = f.force({50, 50}, {{1, {53, 50}}, {2, {50, 57}}});
    EXPECT_DOUBLE_EQ(r.dAlpha, 5.0);
    EXPECT_EQ(r.repellers, 1);
    EXPECT_NEAR(r.force.x(), -1.0, 1e-12);
    EXPECT_NEAR(r.force.y(), 0.0, 1e-12);
    EXPECT_FALSE(r.boundaryActs);
}

TEST(DvfForce, RobotsBeyondPerceptionAreIgnored) {
    Fixture f;
    const ForceResult r = f.force({50, 50}, {{1, {53, 50}}, {2, {50, 57}}, {3, {50, 71}}});
    EXPECT_EQ(r.neighbours, 2);
    EXPECT_DOUBLE_EQ(r.dAlpha, 5.0);
}

TEST(DvfForce, NearestBoundaryPointWithinDAlphaPushesInward) {
    Fixture f;
    // The grid's left edge puts a boundary point at (-0.5, 50.5), 3 cells from the robot.
    // Neighbours at 6 and 6 give d_alpha = 6: no robot pushes, the boundary does with log_0.6(3/6).
    const ForceResult r = f.force({2.5, 50.5}, {{1, {8.5, 50.5}}, {2, {2.5, 56.5}}});
    EXPECT_DOUBLE_EQ(r.dAlpha, 6.0);
    EXPECT_TRUE(r.boundaryActs);
    EXPECT_EQ(r.boundaryPoint, Vec2(-0.5, 50.5));
    EXPECT_NEAR(r.force.x(), std::log(0.5) / std::log(0.6), 1e-12);
    EXPECT_NEAR(r.force.y(), 0.0, 1e-12);
}

TEST(DvfForce, BoundaryPointActsOnlyOnTheRobotNearestToIt) {
    Fixture f;
    // A neighbour at (0.5, 50.5) is 1 cell from the boundary point; the robot, 3 cells away, is not
    // its owner (Eq. 9), so the point does not push it.
    const ForceResult r = f.force({2.5, 50.5}, {{1, {8.5, 50.5}}, {2, {2.5, 56.5}}, {3, {0.5, 50.5}}});
    EXPECT_FALSE(r.boundaryActs);
    // What is left is the neighbour at distance 2 pushing along +x.
    EXPECT_GT(r.force.x(), 0.0);
    EXPECT_NEAR(r.force.y(), 0.0, 1e-12);
}

TEST(DvfForce, DensityLevelOfTheSourceScalesItsForceByOneOverLambda) {
    Fixture f;
    for (int r = 0; r < 100; ++r) {
        for (int c = 52; c < 100; ++c) {
            f.grid.setLevel({r, c}, 2);
        }
    }
    f.boundary = BoundaryField(f.grid);
    // Same geometry as the log-law test: magnitude 1 before scaling. The source stands on level 2.
    const ForceResult high = f.force({50, 50}, {{1, {53, 50}}, {2, {50, 57}}});
    // Eq. 12 relative to level 1, lambda = 5: level 2 pushes with 1/5 of the force.
    EXPECT_NEAR(high.force.x(), -0.2, 1e-12);
    const ForceResult low = f.force({50, 50}, {{1, {51.5, 50}}, {2, {50, 53.5}}});  // both on level 1
    EXPECT_NEAR(low.force.x(), -1.0, 1e-12);
    EXPECT_NEAR(f.law.densityScale(2) / f.law.densityScale(1), 1.0 / f.params.densityLambda, 1e-15);
}

TEST(DvfForce, ForceBaseAChangesTheMagnitudeButNeverTheHeading) {
    const std::vector<Perceived> neighbours = {{1, {53, 51}}, {2, {50, 57}}, {3, {46, 49}}, {4, {58, 58}}};
    Vec2 headings[2];
    const double bases[2] = {0.2, 0.9};
    for (int k = 0; k < 2; ++k) {
        Fixture f;
        f.params.forceBase = bases[k];
        f.law = ForceLaw(f.params);
        headings[k] = commandedHeading({50, 50}, f.force({50, 50}, neighbours), f.grid);
    }
    EXPECT_NEAR((headings[0] - headings[1]).norm(), 0.0, 1e-12);
}

TEST(DvfHeading, RobotOutsideTheAreaHeadsForTheNearestInsideCell) {
    const AreaGrid grid = swarm::test::gridWithRect(30, 30, 10, 10, 20, 20);
    const Vec2 heading = commandedHeading({5.5, 15.5}, ForceResult{}, grid);
    EXPECT_NEAR(heading.x(), 1.0, 1e-12);
    EXPECT_NEAR(heading.y(), 0.0, 1e-12);
}

TEST(MoveHistory, BackAndForthConvergesAfterQMovesButAStraightLineDoesNot) {
    MoveHistory history(4);
    history.push({0.2, 0});
    history.push({-0.2, 0});
    history.push({0.2, 0});
    EXPECT_FALSE(history.converged(0.5));  // only 3 of q = 4 moves
    history.push({-0.2, 0});
    EXPECT_TRUE(history.converged(0.5));

    MoveHistory straight(4);
    for (int i = 0; i < 10; ++i) {
        straight.push({0.2, 0});
    }
    EXPECT_NEAR(straight.sum().x(), 0.8, 1e-12);  // Eq. 13 over the last q moves only
    EXPECT_FALSE(straight.converged(0.5));
}

TEST(DvfController, ConvergedRobotHoldsUntilItsAreaChangesOrARepellerVanishes) {
    Fixture f;
    f.params.historyMoves = 4;
    DvfController dvf(f.params, f.robot);
    const std::vector<Perceived> neighbours = {{1, {53, 50}}, {2, {50, 57}}};
    for (int i = 0; i < 4; ++i) {
        EXPECT_NE(dvf.decide(f.view(neighbours), f.rng), Vec2::Zero());
        dvf.moved(Vec2(i % 2 == 0 ? 0.2 : -0.2, 0));
    }
    ASSERT_TRUE(dvf.converged());
    EXPECT_EQ(dvf.decide(f.view(neighbours), f.rng), Vec2::Zero());
    EXPECT_TRUE(dvf.converged());

    EXPECT_NE(dvf.decide(f.view(neighbours, true), f.rng), Vec2::Zero());
    EXPECT_FALSE(dvf.converged());

    for (int i = 0; i < 4; ++i) {
        dvf.decide(f.view(neighbours), f.rng);
        dvf.moved(Vec2(i % 2 == 0 ? 0.2 : -0.2, 0));
    }
    ASSERT_TRUE(dvf.converged());
    const std::vector<Perceived> repellerGone = {{2, {50, 57}}};
    dvf.decide(f.view(repellerGone), f.rng);
    EXPECT_FALSE(dvf.converged());
}

TEST(DvfController, DAlphaGrowsByTheStepWhileNobodyIsPerceivedAndIsBroadcastFirst) {
    Fixture f;
    DvfController dvf(f.params, f.robot);
    dvf.decide(f.view({{1, {53, 50}}}), f.rng);
    EXPECT_DOUBLE_EQ(dvf.dAlpha(), 3.0);
    dvf.decide(f.view({}), f.rng);
    EXPECT_DOUBLE_EQ(dvf.dAlpha(), 4.0);
    EXPECT_EQ(dvf.broadcast(), (Broadcast{4.0, 0.0, 0.0, 0.0}));
    for (int i = 0; i < 30; ++i) {
        dvf.decide(f.view({}), f.rng);
    }
    EXPECT_DOUBLE_EQ(dvf.dAlpha(), f.robot.perceptionCells);
}

TEST(DvfController, MovesAtTheRobotsTopSpeedAlongTheForce) {
    Fixture f;
    f.robot.speedCellsPerTick = 0.35;
    DvfController dvf(f.params, f.robot);
    // Distances 3 and 7 (d_alpha 5): only the robot at (53, 50) pushes, straight to -x.
    const Vec2 step = dvf.decide(f.view({{1, {53, 50}}, {2, {50, 57}}}), f.rng);
    EXPECT_NEAR(step.x(), -0.35, 1e-12);
    EXPECT_NEAR(step.y(), 0.0, 1e-12);
}
