#include "swarm/core/baselines.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "swarm/config/scenario.hpp"
#include "swarm/core/controllers.hpp"
#include "swarm/sim/simulation.hpp"
#include "test_support.hpp"

using namespace swarm::core;

namespace {

struct Open {
    AreaGrid grid = AreaGrid(100, 100, 1);
    BoundaryField boundary{grid};
    Rng rng{1, 0};
    RobotView view(const Vec2& at, const std::vector<Perceived>& neighbours, bool changed = false) const {
        return RobotView{0, at, neighbours, grid, boundary, changed};
    }
};

/// A scenario of 10 robots on the circle, with `body` after its first two lines (so that a line of `body` is
/// line 3 on), as `flag` chooses.
swarm::core::Result<swarm::config::ScenarioSpec> scenarioWith(const std::string& body,
                                                              const swarm::config::Overrides& flag = {}) {
    return swarm::config::parseScenario("map: \"../maps/circle.pgm\"\nagents: 10\n" + body,
                                        swarm::test::sourcePath("scenarios/inline.textproto"), flag);
}

}  // namespace

TEST(VirtualForce, AttractsBeyondTheThresholdAndRepelsBelowItWithZousLaws) {
    Open w;
    VirtualForceParams p;  // d_th 14, w_A 1, w_R 42
    // 16 cells to the right: attraction 1 * (16 - 14) = 2 toward it.
    EXPECT_TRUE(virtualForce({50, 50}, std::vector<Perceived>{{1, {66, 50}}}, w.boundary, p, 20.0)
                    .isApprox(Vec2(2, 0)));
    // 7 cells below: repulsion 42 / 7 = 6 away from it.
    EXPECT_TRUE(virtualForce({50, 50}, std::vector<Perceived>{{1, {50, 57}}}, w.boundary, p, 20.0)
                    .isApprox(Vec2(0, -6)));
    // Beyond the range of 20: nothing.
    EXPECT_EQ(virtualForce({50, 50}, std::vector<Perceived>{{1, {75, 50}}}, w.boundary, p, 20.0),
              Vec2::Zero());
}

TEST(VirtualForce, OnlyOavfaFeelsTheEdgeCloserThanHalfTheThreshold) {
    Open w;
    VirtualForceParams vfa;
    VirtualForceParams oavfa;
    oavfa.obstacleRepulsion = 10.0;
    // 5 cells from the left edge (the boundary point at x = 0), inside d_th / 2 = 7.
    const Vec2 at(5, 50);
    EXPECT_EQ(virtualForce(at, {}, w.boundary, vfa, 20.0), Vec2::Zero());
    const Vec2 pushed = virtualForce(at, {}, w.boundary, oavfa, 20.0);
    EXPECT_GT(pushed.x(), 0.0);
    EXPECT_NEAR(pushed.norm(), 10.0 / w.boundary.nearestWithin(at, 1e9)->distance, 1e-12);
}

TEST(VirtualForce, ARobotPushedAgainstTheEdgeStopsAtTheWall) {
    Open w;
    VirtualForceController vfa(VirtualForceParams{}, RobotParams{20.0, 0.5});
    // A neighbour 2 cells to its right pushes it left with 21; it stands 0.3 from the edge.
    const Vec2 step = vfa.decide(w.view({0.3, 50}, {{1, {2.3, 50}}}), w.rng);
    EXPECT_TRUE(w.grid.insideAt(Vec2(0.3, 50) + step)) << step.transpose();
    EXPECT_LE(step.norm(), 0.5);
}

TEST(KMeansDcc, TheLocalCentroidIsThatOfTheCellsNearerToTheRobotWeightedByDensity) {
    AreaGrid row(10, 1, 1);
    // Self at x = 2.5, a neighbour at x = 5.5: cells 0..3 are ours (cell 4, at 4.5, is the neighbour's).
    const std::vector<Perceived> neighbour = {{1, {5.5, 0.5}}};
    EXPECT_TRUE(localCentroid({2.5, 0.5}, neighbour, row, 20.0)->isApprox(Vec2(2.0, 0.5)));
    row.setLevel({0, 0}, 3);  // (3 * 0.5 + 1.5 + 2.5 + 3.5) / 6
    EXPECT_TRUE(localCentroid({2.5, 0.5}, neighbour, row, 20.0)->isApprox(Vec2(1.5, 0.5)));
    // Within a range of 1.2 only cells 1..3 are near enough: their mean is 2.5 (cell 0 at 2 cells is out).
    EXPECT_TRUE(localCentroid({2.5, 0.5}, neighbour, row, 1.2)->isApprox(Vec2(2.5, 0.5)));
}

TEST(KMeansDcc, StepsTowardTheMeanOfTheWindowsCentroidsAtMostAtTopSpeed) {
    AreaGrid row(10, 1, 1);
    BoundaryField boundary(row);
    Rng rng(1, 0);
    KMeansDccParams lloyd;
    lloyd.windowTicks = 1;
    KMeansDccController cvt(lloyd, RobotParams{20.0, 10.0});
    const std::vector<Perceived> neighbour = {{1, {5.5, 0.5}}};
    const Vec2 step = cvt.decide(RobotView{0, {3.0, 0.5}, neighbour, row, boundary, false}, rng);
    // Lloyd's step: all the way to the centroid, when the top speed allows.
    EXPECT_TRUE(step.isApprox(*localCentroid({3.0, 0.5}, neighbour, row, 20.0) - Vec2(3.0, 0.5)));
    KMeansDccController slow(lloyd, RobotParams{20.0, 0.2});
    EXPECT_NEAR(slow.decide(RobotView{0, {3.0, 0.5}, neighbour, row, boundary, false}, rng).norm(), 0.2,
                1e-12);
}

TEST(Settling, ConvergesAfterQSmallMovesHoldsAndIsReleasedByAChangeOrALostNeighbour) {
    Open w;
    SettleParams p;
    p.historyMoves = 3;
    Settling settling(p);
    const std::vector<Perceived> neighbours = {{1, {55, 50}}, {2, {50, 65}}};
    for (int i = 0; i < 3; ++i) {
        EXPECT_FALSE(settling.holds(w.view({50, 50}, neighbours), 10.0));
        settling.moved({0.1, 0});
    }
    ASSERT_TRUE(settling.converged());
    EXPECT_TRUE(settling.holds(w.view({50, 50}, neighbours), 10.0));
    // Robot 2 (15 away, beyond the 10 that count as close) vanishing does not wake it; robot 1 does.
    EXPECT_TRUE(settling.holds(w.view({50, 50}, {{1, {56, 50}}}), 10.0));
    EXPECT_FALSE(settling.holds(w.view({50, 50}, {{2, {50, 65}}}), 10.0));
    EXPECT_FALSE(settling.converged());
    for (int i = 0; i < 3; ++i) {
        settling.holds(w.view({50, 50}, neighbours), 10.0);
        settling.moved({0.1, 0});
    }
    EXPECT_FALSE(settling.holds(w.view({50, 50}, neighbours, true), 10.0));  // the area changed within range
}

TEST(Controllers, EveryNameBuildsItsControllerAndNamesItBack) {
    for (const std::string& name : controllerNames()) {
        const auto spec = defaultController(name);
        ASSERT_TRUE(spec) << name;
        EXPECT_EQ(controllerName(*spec), name);
        EXPECT_NE(makeController(*spec, RobotParams{}), nullptr);
    }
    EXPECT_FALSE(defaultController("ants"));
}

TEST(Controllers, TheScenarioChoosesAControllerAndTheFlagReplacesItWithItsDefaults) {
    auto vfa = scenarioWith("controller {\n  vfa { threshold: 10 }\n}\n");
    ASSERT_TRUE(vfa) << vfa.error();
    EXPECT_EQ(controllerName(vfa.value().controller), "vfa");
    EXPECT_DOUBLE_EQ(std::get<VirtualForceParams>(vfa.value().controller).thresholdCells, 10.0);

    swarm::config::Overrides flag;
    flag.controller = "kmeans-dcc";
    auto chosen = scenarioWith("controller {\n  vfa { threshold: 10 }\n}\n", flag);
    ASSERT_TRUE(chosen) << chosen.error();
    EXPECT_EQ(std::get<KMeansDccParams>(chosen.value().controller).windowTicks, 5);
    flag.controller = "vfa";  // the file's own choice: its parameters stay
    auto same = scenarioWith("controller {\n  vfa { threshold: 10 }\n}\n", flag);
    ASSERT_TRUE(same) << same.error();
    EXPECT_DOUBLE_EQ(std::get<VirtualForceParams>(same.value().controller).thresholdCells, 10.0);

    auto noObstacles = scenarioWith("controller {\n  oavfa { obstacle_repulsion: 0 }\n}\n");
    ASSERT_FALSE(noObstacles);
    EXPECT_NE(noObstacles.error().find(":4:11: oavfa.obstacle_repulsion = 0 is not allowed"),
              std::string::npos)
        << noObstacles.error();
    flag.controller = "ants";
    auto unknown = scenarioWith("", flag);
    ASSERT_FALSE(unknown);
    EXPECT_NE(
        unknown.error().find(
            "--controller ants is not a controller: one of dvf, vfa, oavfa, kmeans-dcc, baps, disperse"),
        std::string::npos)
        << unknown.error();
}

TEST(Controllers, TheRecordGetsEveryParameterOfTheControllerWithItsDefaults) {
    auto vfa = scenarioWith("controller { vfa { threshold: 10 } }\n");
    ASSERT_TRUE(vfa) << vfa.error();
    EXPECT_EQ(vfa.value().controllerParameters,
              R"({"threshold":10,"attraction":1,"repulsion":42,"settle":{"epsilon":0.5,"history_moves":10,)"
              R"("hold_when_converged":true}})");
    swarm::config::Overrides flag;
    flag.controller = "disperse";  // another controller than the file's: its defaults, not the file's values
    auto disperse = scenarioWith("controller { vfa { threshold: 10 } }\n", flag);
    ASSERT_TRUE(disperse) << disperse.error();
    EXPECT_EQ(disperse.value().controllerParameters.rfind(R"({"spacing":10,"settle":{)", 0), 0U)
        << disperse.value().controllerParameters;
    // DVF given at the top level, the older way: its own parameters, not the robot's speed and range.
    auto dvf = scenarioWith("dvf { a: 0.5 speed: 0.3 }\n");
    ASSERT_TRUE(dvf) << dvf.error();
    EXPECT_NE(dvf.value().controllerParameters.find(R"("a":0.5)"), std::string::npos)
        << dvf.value().controllerParameters;
    EXPECT_EQ(dvf.value().controllerParameters.find("speed"), std::string::npos)
        << dvf.value().controllerParameters;
}

TEST(Disperse, ARobotPartsFromItsNearestNeighbourAtTopSpeedAndStandsWhenNoneIsClose) {
    Open w;
    DisperseController disperse(DisperseParams{}, RobotParams{20.0, 0.2});  // spacing 10
    // The nearest is 5 cells off, along (3, 4): the step is 0.2 away from it, (-0.12, -0.16); the one 8 cells
    // off does not count.
    const Vec2 step = disperse.decide(w.view({50, 50}, {{1, {53, 54}}, {2, {42, 50}}}), w.rng);
    EXPECT_TRUE(step.isApprox(Vec2(-0.12, -0.16))) << step.transpose();
    EXPECT_EQ(disperse.decide(w.view({50, 50}, {{1, {60.5, 50}}}), w.rng), Vec2::Zero());
    EXPECT_EQ(disperse.decide(w.view({50, 50}, {}), w.rng), Vec2::Zero());
}

TEST(Disperse, TheScenarioSetsItsSpacingAndRefusesNoSpacing) {
    auto six = scenarioWith("controller { disperse { spacing: 6 } }\n");
    ASSERT_TRUE(six) << six.error();
    EXPECT_EQ(controllerName(six.value().controller), "disperse");
    EXPECT_DOUBLE_EQ(std::get<DisperseParams>(six.value().controller).spacingCells, 6.0);
    auto none = scenarioWith("controller {\n  disperse { spacing: 0 }\n}\n");
    ASSERT_FALSE(none);
    EXPECT_NE(none.error().find(
                  ":4:14: disperse.spacing = 0 is not allowed: the spacing must be in (0, 1000] cells"),
              std::string::npos)
        << none.error();
}

TEST(Pheromone, DiffusesToInsideNeighboursOnlyThenEvaporates) {
    AreaGrid row(4, 1, 1);
    row.setLevel({0, 3}, 0);  // an obstacle at the end: nothing flows into it
    PheromoneField field(row);
    field.deposit({1.5, 0.5}, 1.0, row);
    field.deposit({3.5, 0.5}, 5.0, row);  // on the obstacle: not laid
    field.step(PheromoneParams{1.0, 0.1, 0.2}, row);
    // Cell 1: 1 + 0.2 * ((0 - 1) + (0 - 1)) = 0.6, then 10 % evaporates; cells 0 and 2: 0.2 each, less 10 %.
    EXPECT_NEAR(field.at({0, 1}), 0.54, 1e-12);
    EXPECT_NEAR(field.at({0, 0}), 0.18, 1e-12);
    EXPECT_NEAR(field.at({0, 2}), 0.18, 1e-12);
    EXPECT_EQ(field.at({0, 3}), 0.0);
    EXPECT_NEAR(field.total(), 0.9, 1e-12);  // diffusion keeps what it moves; evaporation takes 10 %
}

TEST(Baps, ARobotMovesAtTopSpeedAwayFromThePheromoneAndStandsWhereItIsEven) {
    Open w;
    PheromoneField field(w.grid);
    field.deposit({52.5, 50.5}, 4.0, w.grid);  // to its right: a gradient of 4 / 2 = 2 from the cell 2 away
    BapsController baps(BapsParams{}, RobotParams{20.0, 0.2});
    RobotView view = w.view({50.5, 50.5}, {});
    view.pheromone = &field;
    const Vec2 step = baps.decide(view, w.rng);
    EXPECT_NEAR(step.x(), -0.2, 1e-12);
    EXPECT_NEAR(step.y(), 0.0, 1e-12);
    PheromoneField even(w.grid);
    view.pheromone = &even;
    EXPECT_EQ(baps.decide(view, w.rng), Vec2::Zero());
}

TEST(Baps, TheSimulatorSharesOnePheromoneFieldAndTheRunIsTheSameTwice) {
    auto spec = swarm::config::loadScenario(swarm::test::sourcePath("scenarios/paper/p01.textproto"));
    ASSERT_TRUE(spec) << spec.error();
    spec.value().controller = BapsParams{};
    spec.value().maxTicks = 200;
    const auto first = swarm::sim::runScenario(spec.value(), {});
    const auto second = swarm::sim::runScenario(spec.value(), {});
    EXPECT_EQ(first.summary.final.coverageRate, second.summary.final.coverageRate);
    EXPECT_GT(first.summary.totalDistance, 0.0);
    swarm::sim::Simulation sim(spec.value());
    sim.step();
    ASSERT_NE(sim.pheromone(), nullptr);
    // 47 robots laid one each (none on the same cell or outside at the start), then 5 % evaporated.
    EXPECT_NEAR(sim.pheromone()->total(), 47 * 0.95, 1e-9);
}
