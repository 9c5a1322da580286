#include "swarm/core/dvf.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace swarm::core {

ForceLaw::ForceLaw(const DvfParams& params)
    : inverseLogBase_(1.0 / std::log(params.forceBase)), inverseLambda_(1.0 / params.densityLambda) {
    for (std::size_t level = 0; level < scale_.size(); ++level) {
        scale_[level] = std::pow(inverseLambda_, std::max(0, static_cast<int>(level) - 1));
    }
}

double ForceLaw::densityScale(AreaGrid::Level level) const {
    // Eq. 12 with T_k = T_1 + k − 1, divided by its level-1 value so that level 1 feels the plain F
    // as Sec. 3.4 says; T_1 itself cancels (docs/algorithm.md).
    if (level < scale_.size()) {
        return scale_[level == 0 ? 1 : level];
    }
    return std::pow(inverseLambda_, level - 1);
}

double ForceLaw::magnitude(double distance, double dAlpha) const {
    if (distance >= dAlpha) {
        return 0.0;
    }
    return std::log(distance / dAlpha) * inverseLogBase_;  // log_a(d/d_α)
}

ForceResult computeForce(const Vec2& self, double previousDAlpha, std::span<const Perceived> neighbours,
                         const AreaGrid& grid, const BoundaryField& boundary, const ForceLaw& law,
                         const DvfParams& params, double dMaxCells, Rng& rng,
                         std::vector<std::uint32_t>* repellerIds) {
    ForceResult result;
    const double dMax = dMaxCells;
    // Each distance is needed twice; the scratch buffer keeps the hot loop free of allocations.
    thread_local std::vector<double> distances;
    distances.resize(neighbours.size());

    // Eq. 7: d_α is the mean distance to the robots perceived within d_max.
    double distanceSum = 0.0;
    for (std::size_t k = 0; k < neighbours.size(); ++k) {
        const double d = (neighbours[k].pos - self).norm();
        distances[k] = d;
        if (d <= dMax) {
            distanceSum += d;
            ++result.neighbours;
        }
    }
    result.dAlpha = result.neighbours > 0 ? distanceSum / result.neighbours
                                          : std::min(dMax, previousDAlpha + params.dAlphaStepCells);

    // Eq. 8: only robots closer than d_α repel, with the log_a law, pointing from them to us.
    // d_α <= d_max, so this also leaves out robots beyond perception.
    if (repellerIds != nullptr) {
        repellerIds->clear();
    }
    for (std::size_t k = 0; k < neighbours.size(); ++k) {
        const double d = distances[k];
        if (d >= result.dAlpha) {
            continue;
        }
        ++result.repellers;
        if (repellerIds != nullptr) {
            repellerIds->push_back(neighbours[k].id);
        }
        Vec2 direction;
        double magnitude;
        if (d > 1e-9) {
            direction = (self - neighbours[k].pos) / d;
            magnitude = law.magnitude(d, result.dAlpha);
        } else {
            // Two robots on one point: the law is infinite and the direction undefined; push a
            // random way with the force of a robot at a hundredth of d_α.
            const double angle = rng.uniform(0.0, 2.0 * std::numbers::pi);
            direction = Vec2(std::cos(angle), std::sin(angle));
            magnitude = law.magnitude(0.01 * result.dAlpha, result.dAlpha);
        }
        result.force += law.densityScale(grid.levelAt(neighbours[k].pos)) * magnitude * direction;  // Eq. 12
    }

    // Eq. 9: the nearest boundary point within d_α pushes us only if we are the robot nearest to it.
    if (const auto hit = boundary.nearestWithin(self, result.dAlpha);
        hit && hit->distance < result.dAlpha && hit->distance > 1e-9) {
        const double ownSq = hit->distance * hit->distance;
        const bool nearestRobot = std::none_of(neighbours.begin(), neighbours.end(), [&](const Perceived& n) {
            return (n.pos - hit->point).squaredNorm() < ownSq;
        });
        if (nearestRobot) {
            result.boundaryActs = true;
            result.boundaryPoint = hit->point;
            const Vec2 direction = (self - hit->point) / hit->distance;
            result.force += law.densityScale(grid.levelAt(self)) *
                            law.magnitude(hit->distance, result.dAlpha) * direction;
        }
    }
    return result;  // Eq. 10: F = Σ f_i + f_p
}

Vec2 commandedHeading(const Vec2& self, const ForceResult& force, const AreaGrid& grid) {
    if (!grid.insideAt(self)) {
        return headingIntoArea(self, grid);
    }
    const double magnitude = force.force.norm();
    return magnitude > 1e-12 ? Vec2(force.force / magnitude) : Vec2::Zero();
}

void MoveHistory::push(const Vec2& move) {
    if (moves_.empty()) {
        return;
    }
    sum_ += move - moves_[next_];
    moves_[next_] = move;
    next_ = (next_ + 1) % moves_.size();
    count_ = std::min(count_ + 1, moves_.size());
}

void MoveHistory::clear() {
    std::fill(moves_.begin(), moves_.end(), Vec2::Zero());
    next_ = 0;
    count_ = 0;
    sum_ = Vec2::Zero();
}

namespace {

bool allStillPerceived(const std::vector<std::uint32_t>& sortedIds, std::span<const Perceived> neighbours,
                       const Vec2& self, double reachCells) {
    const double reachSq = reachCells * reachCells;
    std::size_t found = 0;
    for (const Perceived& n : neighbours) {
        if ((n.pos - self).squaredNorm() <= reachSq &&
            std::binary_search(sortedIds.begin(), sortedIds.end(), n.id)) {
            ++found;
        }
    }
    return found == sortedIds.size();
}

}  // namespace

std::unique_ptr<Controller> DvfParams::make(const RobotParams& robot) const {
    return std::make_unique<DvfController>(*this, robot);
}

DvfController::DvfController(const DvfParams& params, const RobotParams& robot)
    : params_(params),
      robot_(robot),
      law_(params),
      dAlpha_(robot.perceptionCells),
      history_(params.historyMoves) {}

Vec2 DvfController::decide(const RobotView& view, Rng& rng) {
    if (converged_ && params_.holdWhenConverged) {
        // Algorithm 2 stops a converged robot; we release it when its surroundings change, so that
        // it can follow a dynamic area and fill the gap a failed neighbour leaves (Sec. 3.1, 4.3).
        // Neighbours that merely come and go at the edge of d_max must not release it, or robots
        // oscillating there would wake each other for ever.
        const bool released = view.surroundingsChanged || !view.map.insideAt(view.position) ||
                              !allStillPerceived(repellersAtConvergence_, view.neighbours, view.position,
                                                 robot_.perceptionCells);
        if (!released) {
            return Vec2::Zero();
        }
        converged_ = false;
        history_.clear();
    }
    lastForce_ = computeForce(view.position, dAlpha_, view.neighbours, view.map, view.boundary, law_, params_,
                              robot_.perceptionCells, rng, &repellerIds_);
    dAlpha_ = lastForce_.dAlpha;
    return robot_.speedCellsPerTick * commandedHeading(view.position, lastForce_, view.map);  // Eq. 11
}

void DvfController::moved(const Vec2& displacement) {
    if (converged_ && params_.holdWhenConverged) {
        return;
    }
    history_.push(displacement);
    const bool nowConverged = history_.converged(params_.epsilonCells);
    if (nowConverged && !converged_) {
        repellersAtConvergence_ = repellerIds_;
        std::sort(repellersAtConvergence_.begin(), repellersAtConvergence_.end());
    }
    converged_ = nowConverged;
}

}  // namespace swarm::core
