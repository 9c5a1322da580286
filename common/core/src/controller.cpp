#include "swarm/core/controller.hpp"

#include <cstdio>

namespace swarm::core {

Vec2 stopAtWall(const Vec2& position, Vec2 step, const AreaGrid& map) {
    for (int halvings = 0; halvings < 4; ++halvings, step *= 0.5) {
        if (map.insideAt(position + step)) {
            return step;
        }
    }
    return Vec2::Zero();
}

std::optional<std::string> positionFault(std::uint32_t id, const Vec2& position, const AreaGrid& map) {
    char where[96];
    std::snprintf(where, sizeof where, "robot %u stands at (%g, %g)", id, position.x(), position.y());
    if (!position.allFinite()) {
        return std::string(where) + ": not a position";
    }
    if (!map.contains(AreaGrid::cellAt(position))) {
        return std::string(where) + ", off the " + std::to_string(map.width()) + " x " +
               std::to_string(map.height()) + " map";
    }
    return std::nullopt;
}

Vec2 headingIntoArea(const Vec2& self, const AreaGrid& map) {
    if (const auto target = map.nearestInside(self)) {
        const Vec2 toward = AreaGrid::centre(*target) - self;
        const double d = toward.norm();
        return d > 1e-12 ? Vec2(toward / d) : Vec2::Zero();
    }
    return Vec2::Zero();
}

Robot::Robot(std::uint32_t id, const Vec2& start, const RobotParams& params,
             std::unique_ptr<Controller> controller, double actuatorDelayTicks, const Vec2& lastMove)
    : id_(id),
      position_(start),
      params_(params),
      controller_(std::move(controller)),
      actuator_(actuatorDelayTicks),
      lastMove_(lastMove) {}

Vec2 Robot::decide(std::span<const Perceived> neighbours, const AreaGrid& map, const BoundaryField& boundary,
                   bool surroundingsChanged, Rng& rng, const PheromoneField* pheromone) {
    const Vec2 command = controller_->decide(
        RobotView{id_, position_, neighbours, map, boundary, surroundingsChanged, pheromone}, rng);
    // A controller that moves at the top speed computes it as speed x unit heading, whose length can be a
    // rounding above the speed: only a real excess is cut, so that such a move stays bit for bit its own.
    const double length = command.norm();
    const double top = params_.speedCellsPerTick;
    return length > top * (1.0 + 1e-12) ? Vec2(command * (top / length)) : command;
}

void Robot::move(const Vec2& command) {
    lastMove_ = actuator_.execute(command);
    position_ += lastMove_;
    distance_ += lastMove_.norm();
    controller_->moved(lastMove_);
}

}  // namespace swarm::core
