#include "swarm/core/controller.hpp"

#include <algorithm>
#include <cmath>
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

Vec2 stopAtMapEdge(const Vec2& position, const Vec2& step, const AreaGrid& map) {
    const auto onMap = [&](const Vec2& p) { return map.contains(AreaGrid::cellAt(p)); };
    if (onMap(position + step)) {
        return step;
    }
    double share = 1.0;
    const double edges[2] = {static_cast<double>(map.width()), static_cast<double>(map.height())};
    for (int axis = 0; axis < 2; ++axis) {
        const double end = position[axis] + step[axis];
        const double last = std::nextafter(edges[axis], 0.0);  // the map's last point along this axis
        if (end < 0.0) {
            share = std::min(share, -position[axis] / step[axis]);
        } else if (end > last) {
            share = std::min(share, (last - position[axis]) / step[axis]);
        }
    }
    const Vec2 shortened = std::max(0.0, share) * step;
    return onMap(position + shortened) ? shortened : Vec2::Zero();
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

void Robot::move(const Vec2& command, const AreaGrid& map) {
    lastMove_ = stopAtMapEdge(position_, actuator_.execute(command), map);
    position_ += lastMove_;
    distance_ += lastMove_.norm();
    controller_->moved(lastMove_);
}

}  // namespace swarm::core
