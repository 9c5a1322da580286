#include "swarm/core/noise.hpp"

#include <cmath>

namespace swarm::core {

Vec2 perturbRange(const Vec2& self, const Vec2& other, double sigmaCells, Rng& rng) {
    if (sigmaCells <= 0.0) {
        return other;
    }
    const Vec2 offset = other - self;
    const double range = offset.norm();
    if (range < 1e-12) {
        return other;
    }
    const double noisyRange = std::max(0.0, range + sigmaCells * rng.normal());
    return self + offset * (noisyRange / range);
}

ActuatorDelay::ActuatorDelay(double delayTicks)
    : wholeTicks_(static_cast<int>(std::floor(delayTicks))), fraction_(delayTicks - std::floor(delayTicks)) {}

Vec2 ActuatorDelay::execute(const Vec2& commanded) {
    commands_.push_front(commanded);
    // A robot stands still before its first command, so missing history is a zero command.
    const auto at = [this](std::size_t ticksAgo) {
        return ticksAgo < commands_.size() ? commands_[ticksAgo] : Vec2::Zero();
    };
    Vec2 executed = (1.0 - fraction_) * at(wholeTicks_) + fraction_ * at(wholeTicks_ + 1);
    while (commands_.size() > static_cast<std::size_t>(wholeTicks_) + 2) {
        commands_.pop_back();
    }
    return executed;
}

}  // namespace swarm::core
