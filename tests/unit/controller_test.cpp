#include "swarm/core/controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "swarm/core/controllers.hpp"

using namespace swarm::core;

namespace {

/// A controller that commands what it is told and remembers what the driver reports.
class Scripted final : public Controller {
  public:
    explicit Scripted(std::vector<Vec2> commands) : commands_(std::move(commands)) {}
    Vec2 decide(const RobotView& view, Rng&) override {
        seenPositions.push_back(view.position);
        seenNeighbours = view.neighbours.size();
        return commands_[next_++ % commands_.size()];
    }
    void moved(const Vec2& displacement) override { reported.push_back(displacement); }
    bool converged() const override { return false; }
    Broadcast broadcast() const override { return {}; }

    std::vector<Vec2> seenPositions;
    std::size_t seenNeighbours = 0;
    std::vector<Vec2> reported;

  private:
    std::vector<Vec2> commands_;
    std::size_t next_ = 0;
};

struct World {
    AreaGrid grid = AreaGrid(40, 40, 1);
    BoundaryField boundary{grid};
    Rng rng{1, 0};
};

}  // namespace

TEST(Robot, CutsACommandLongerThanTheTopSpeedToItAndKeepsItsDirection) {
    World w;
    auto owned = std::make_unique<Scripted>(std::vector<Vec2>{{3.0, 4.0}});
    Robot robot(7, {10, 10}, RobotParams{20.0, 0.5}, std::move(owned), 0.0);
    const Vec2 command = robot.decide({}, w.grid, w.boundary, false, w.rng);
    EXPECT_NEAR(command.x(), 0.3, 1e-15);
    EXPECT_NEAR(command.y(), 0.4, 1e-15);
}

TEST(Robot, PassesACommandAtTheTopSpeedBitForBit) {
    World w;
    // 0.2 times a unit vector can come out a rounding longer than 0.2; it must not be rescaled.
    const Vec2 unit = Vec2(1.0, 3.0).normalized();
    const Vec2 atSpeed = 0.2 * unit;
    Robot robot(0, {10, 10}, RobotParams{20.0, 0.2}, std::make_unique<Scripted>(std::vector<Vec2>{atSpeed}),
                0.0);
    const Vec2 command = robot.decide({}, w.grid, w.boundary, false, w.rng);
    EXPECT_EQ(command.x(), atSpeed.x());
    EXPECT_EQ(command.y(), atSpeed.y());
}

TEST(Robot, MovesByWhatTheDelayedActuatorDidAndTellsTheController) {
    World w;
    auto owned = std::make_unique<Scripted>(std::vector<Vec2>{{0.1, 0.0}, {0.0, 0.2}});
    Scripted& controller = *owned;
    Robot robot(0, {10, 10}, RobotParams{20.0, 1.0}, std::move(owned), 1.0);  // one whole tick late
    const std::vector<Perceived> neighbours = {{1, {12, 10}}, {2, {10, 13}}};
    robot.move(robot.decide(neighbours, w.grid, w.boundary, false, w.rng), w.grid);
    EXPECT_EQ(robot.position(), Vec2(10, 10));  // stands still before its first command took effect
    robot.move(robot.decide(neighbours, w.grid, w.boundary, false, w.rng), w.grid);
    EXPECT_EQ(robot.position(), Vec2(10.1, 10));
    EXPECT_EQ(robot.lastMove(), Vec2(0.1, 0));
    EXPECT_DOUBLE_EQ(robot.distanceMoved(), 0.1);
    ASSERT_EQ(controller.reported.size(), 2u);
    EXPECT_EQ(controller.reported[0], Vec2::Zero());
    EXPECT_EQ(controller.reported[1], Vec2(0.1, 0));
    EXPECT_EQ(controller.seenPositions.back(), Vec2(10, 10));  // decided before it moved
    EXPECT_EQ(controller.seenNeighbours, 2u);
}

TEST(Robot, CannotDriveOffTheMapAndKeepsItsHeadingUpToTheEdge) {
    World w;  // 40 x 40 cells
    Robot robot(0, {39, 20}, RobotParams{20.0, 5.0}, std::make_unique<Scripted>(std::vector<Vec2>{{4, 2}}),
                0.0);
    robot.move(robot.decide({}, w.grid, w.boundary, false, w.rng), w.grid);
    EXPECT_LT(robot.position().x(), 40.0);
    EXPECT_NEAR(robot.position().x(), 40.0, 1e-9);
    EXPECT_NEAR(robot.position().y(), 20.5, 1e-9) << "a quarter of the way: the same heading";
    EXPECT_EQ(positionFault(0, robot.position(), w.grid), std::nullopt);
    EXPECT_EQ(stopAtMapEdge({10, 10}, {3, -4}, w.grid), Vec2(3, -4)) << "a step that stays on is its own";
    EXPECT_EQ(stopAtMapEdge({0, 10}, {-1, 0}, w.grid), Vec2::Zero());
}

TEST(Robot, APositionThatIsNoNumberOrOffTheMapIsAFaultThatSaysWhere) {
    const AreaGrid map(40, 30, 1);
    EXPECT_EQ(positionFault(3, {39.9, 0}, map), std::nullopt);
    EXPECT_EQ(positionFault(3, {std::nan(""), 2}, map), "robot 3 stands at (nan, 2): not a position");
    EXPECT_EQ(positionFault(3, {40, 2}, map), "robot 3 stands at (40, 2), off the 40 x 30 map");
    EXPECT_EQ(positionFault(3, {1, -0.5}, map), "robot 3 stands at (1, -0.5), off the 40 x 30 map");
}

TEST(Controllers, TheDefaultSpecIsDvfAndBuildsADvfController) {
    const ControllerSpec spec;
    EXPECT_EQ(controllerName(spec), "dvf");
    const auto controller = makeController(spec, RobotParams{});
    ASSERT_NE(dynamic_cast<const DvfController*>(controller.get()), nullptr);
    EXPECT_FALSE(controller->converged());
}
