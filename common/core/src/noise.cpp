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
    : wholeTicks_(static_cast<int>(std::floor(delayTicks))),
      fraction_(delayTicks - std::floor(delayTicks)),
      ring_(static_cast<std::size_t>(wholeTicks_) + 2, Vec2::Zero()) {}

Vec2 ActuatorDelay::execute(const Vec2& commanded) {
    newest_ = (newest_ + 1) % ring_.size();
    ring_[newest_] = commanded;
    const auto ticksAgo = [this](std::size_t k) -> const Vec2& {
        return ring_[(newest_ + ring_.size() - k) % ring_.size()];
    };
    if (fraction_ == 0.0) {
        return ticksAgo(wholeTicks_);
    }
    return (1.0 - fraction_) * ticksAgo(wholeTicks_) + fraction_ * ticksAgo(wholeTicks_ + 1);
}

}  // namespace swarm::core
