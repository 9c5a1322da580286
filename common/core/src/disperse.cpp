#include "swarm/core/disperse.hpp"

namespace swarm::core {

std::unique_ptr<Controller> DisperseParams::make(const RobotParams& robot) const {
    return std::make_unique<DisperseController>(*this, robot);
}

Vec2 DisperseController::decide(const RobotView& view, Rng&) {
    if (settling_.holds(view, params_.spacingCells)) {
        return Vec2::Zero();
    }
    if (!view.map.insideAt(view.position)) {
        return robot_.speedCellsPerTick * headingIntoArea(view.position, view.map);
    }
    const Perceived* nearest = nullptr;
    double nearestCells = params_.spacingCells;
    for (const Perceived& n : view.neighbours) {
        const double d = (n.pos - view.position).norm();
        if (d < nearestCells && d > 1e-9) {  // two robots on one point have no direction to part in
            nearest = &n;
            nearestCells = d;
        }
    }
    if (nearest == nullptr) {
        return Vec2::Zero();
    }
    return stopAtWall(view.position, robot_.speedCellsPerTick / nearestCells * (view.position - nearest->pos),
                      view.map);
}

}  // namespace swarm::core
