#include "swarm/core/baselines.hpp"

#include <algorithm>
#include <cmath>

namespace swarm::core {

namespace {

/// The ids of the neighbours perceived within `reachCells` (all of them when it is unset), sorted.
std::vector<std::uint32_t> idsWithin(const RobotView& view, std::optional<double> reachCells = std::nullopt) {
    std::vector<std::uint32_t> ids;
    for (const Perceived& n : view.neighbours) {
        if (!reachCells || (n.pos - view.position).squaredNorm() <= *reachCells * *reachCells) {
            ids.push_back(n.id);
        }
    }
    std::sort(ids.begin(), ids.end());
    return ids;
}

/// `step` cut to `limit` cells, its direction kept.
Vec2 clampedTo(const Vec2& step, double limit) {
    const double length = step.norm();
    return length > limit ? Vec2(step * (limit / length)) : step;
}

}  // namespace

bool Settling::holds(const RobotView& view, double nearCells) {
    if (converged_ && params_.holdWhenConverged) {
        // As DVF's robots: released by a change of the area within range, by being outside it, or by a close
        // neighbour of the time of convergence no longer perceived at all (a failed robot leaves a gap to
        // fill); one that merely moved a little farther does not wake it.
        const std::vector<std::uint32_t> perceived = idsWithin(view);
        const bool allThere = std::includes(perceived.begin(), perceived.end(), nearAtConvergence_.begin(),
                                            nearAtConvergence_.end());
        if (!view.surroundingsChanged && view.map.insideAt(view.position) && allThere) {
            return true;
        }
        converged_ = false;
        history_.clear();
    }
    lastNear_ = idsWithin(view, nearCells);
    return false;
}

void Settling::moved(const Vec2& displacement) {
    if (converged_ && params_.holdWhenConverged) {
        return;
    }
    history_.push(displacement);
    const bool nowConverged = history_.converged(params_.epsilonCells);
    if (nowConverged && !converged_) {
        nearAtConvergence_ = lastNear_;
    }
    converged_ = nowConverged;
}

Vec2 virtualForce(const Vec2& self, std::span<const Perceived> neighbours, const BoundaryField& boundary,
                  const VirtualForceParams& params, double rangeCells) {
    Vec2 force = Vec2::Zero();
    for (const Perceived& n : neighbours) {
        const Vec2 toward = n.pos - self;
        const double d = toward.norm();
        if (d > rangeCells || d < 1e-9) {
            continue;  // beyond communication, or on the same point (no direction to push)
        }
        const Vec2 unit = toward / d;
        if (d > params.thresholdCells) {
            force += params.attraction * (d - params.thresholdCells) * unit;
        } else if (d < params.thresholdCells) {
            force -= params.repulsion / d * unit;
        }
    }
    if (params.obstacleRepulsion > 0) {
        if (const auto hit = boundary.nearestWithin(self, 0.5 * params.thresholdCells);
            hit && hit->distance < 0.5 * params.thresholdCells && hit->distance > 1e-9) {
            force += params.obstacleRepulsion / hit->distance * ((self - hit->point) / hit->distance);
        }
    }
    return force;
}

std::unique_ptr<Controller> VirtualForceParams::make(const RobotParams& robot) const {
    return std::make_unique<VirtualForceController>(*this, robot);
}

Vec2 VirtualForceController::decide(const RobotView& view, Rng&) {
    if (settling_.holds(view, params_.thresholdCells)) {
        return Vec2::Zero();
    }
    if (!view.map.insideAt(view.position)) {
        return robot_.speedCellsPerTick * headingIntoArea(view.position, view.map);
    }
    const Vec2 force =
        virtualForce(view.position, view.neighbours, view.boundary, params_, robot_.perceptionCells);
    return stopAtWall(view.position, clampedTo(force, robot_.speedCellsPerTick), view.map);
}

std::optional<Vec2> localCentroid(const Vec2& self, std::span<const Perceived> neighbours,
                                  const AreaGrid& map, double rangeCells) {
    // Only neighbours within twice the range can be nearer to a cell within range than we are.
    std::vector<Vec2> rivals;
    for (const Perceived& n : neighbours) {
        if ((n.pos - self).squaredNorm() <= 4.0 * rangeCells * rangeCells) {
            rivals.push_back(n.pos);
        }
    }
    const int r0 = std::max(0, static_cast<int>(std::floor(self.y() - rangeCells)));
    const int r1 = std::min(map.height() - 1, static_cast<int>(std::floor(self.y() + rangeCells)));
    const int c0 = std::max(0, static_cast<int>(std::floor(self.x() - rangeCells)));
    const int c1 = std::min(map.width() - 1, static_cast<int>(std::floor(self.x() + rangeCells)));
    Vec2 weighted = Vec2::Zero();
    double mass = 0.0;
    for (int row = r0; row <= r1; ++row) {
        for (int col = c0; col <= c1; ++col) {
            const AreaGrid::Level level = map.level({row, col});
            const Vec2 centre = AreaGrid::centre({row, col});
            const double ownSq = (centre - self).squaredNorm();
            if (level == 0 || ownSq > rangeCells * rangeCells) {
                continue;
            }
            const bool ours = std::none_of(rivals.begin(), rivals.end(),
                                           [&](const Vec2& p) { return (centre - p).squaredNorm() < ownSq; });
            if (ours) {
                weighted += level * centre;
                mass += level;
            }
        }
    }
    return mass > 0 ? std::optional<Vec2>(weighted / mass) : std::nullopt;
}

std::unique_ptr<Controller> KMeansDccParams::make(const RobotParams& robot) const {
    return std::make_unique<KMeansDccController>(*this, robot);
}

Vec2 KMeansDccController::decide(const RobotView& view, Rng&) {
    if (settling_.holds(view, 0.5 * robot_.perceptionCells)) {
        return Vec2::Zero();
    }
    if (!view.map.insideAt(view.position)) {
        return robot_.speedCellsPerTick * headingIntoArea(view.position, view.map);
    }
    const auto centroid = localCentroid(view.position, view.neighbours, view.map, robot_.perceptionCells);
    if (!centroid) {
        return Vec2::Zero();
    }
    window_.push_back(*centroid);
    if (static_cast<int>(window_.size()) > params_.windowTicks) {
        window_.pop_front();
    }
    Vec2 target = Vec2::Zero();
    for (const Vec2& c : window_) {
        target += c;
    }
    target /= static_cast<double>(window_.size());
    return stopAtWall(view.position,
                      clampedTo(params_.gain * (target - view.position), robot_.speedCellsPerTick), view.map);
}

Vec2 pheromoneGradient(const Vec2& self, const PheromoneField& field, const AreaGrid& map,
                       double senseCells) {
    // From the centre of the robot's own cell: its own deposit there then pushes it no way at all.
    const Cell own = AreaGrid::cellAt(self);
    const Vec2 from = AreaGrid::centre(own);
    const double here = field.at(own);
    const int reach = static_cast<int>(std::ceil(senseCells));
    Vec2 gradient = Vec2::Zero();
    for (int row = own.row - reach; row <= own.row + reach; ++row) {
        for (int col = own.col - reach; col <= own.col + reach; ++col) {
            const Cell c{row, col};
            const Vec2 toward = AreaGrid::centre(c) - from;
            const double d = toward.norm();
            if (c == own || !map.inside(c) || d > senseCells || d < 1e-9) {
                continue;
            }
            gradient += (field.at(c) - here) / d * (toward / d);
        }
    }
    return gradient;
}

std::unique_ptr<Controller> BapsParams::make(const RobotParams& robot) const {
    return std::make_unique<BapsController>(*this, robot);
}

Vec2 BapsController::decide(const RobotView& view, Rng&) {
    if (settling_.holds(view, 0.5 * robot_.perceptionCells) || view.pheromone == nullptr) {
        return Vec2::Zero();
    }
    if (!view.map.insideAt(view.position)) {
        return robot_.speedCellsPerTick * headingIntoArea(view.position, view.map);
    }
    const Vec2 gradient = pheromoneGradient(view.position, *view.pheromone, view.map, params_.senseCells);
    const double strength = gradient.norm();
    if (strength < params_.standBelow * params_.field.depositPerTick) {
        return Vec2::Zero();
    }
    return stopAtWall(view.position, -robot_.speedCellsPerTick / strength * gradient, view.map);
}

}  // namespace swarm::core
