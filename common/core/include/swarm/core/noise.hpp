#pragma once
/// The paper's Table 4 noise: sensor range noise, lost observations and actuator delay.

#include <vector>

#include "swarm/core/area_grid.hpp"
#include "swarm/core/rng.hpp"

namespace swarm::core {

struct NoiseParams {
    /// Table 4's a: range noise σ = a · d_max (cells). 0 disables it.
    double rangeNoiseFactor = 0.0;
    /// For how many ticks a robot keeps using a neighbour's last heard position when no newer beacon
    /// arrives (lost or late on the link, docs/network.md). 0: only this tick's beacons count.
    int staleTicks = 10;
    /// Actuator delay, in ticks (fractions allowed: 50 ms at 100 ms per tick is 0.5).
    double actuatorDelayTicks = 0.0;
};

/// A neighbour's position as a range sensor with Gaussian error σ (cells) reports it: the bearing is
/// exact, the range is off by N(0, σ²) (never below zero).
Vec2 perturbRange(const Vec2& self, const Vec2& other, double sigmaCells, Rng& rng);

/// Delays the commands a robot gives its actuator by a fixed time. With delay D = k + φ ticks
/// (k whole, φ in [0,1)), the motion during a tick follows the command of k + 1 ticks ago for the
/// first φ of the tick and the command of k ticks ago for the rest.
class ActuatorDelay {
  public:
    explicit ActuatorDelay(double delayTicks);

    /// Records this tick's commanded velocity and returns the one executed during this tick.
    Vec2 execute(const Vec2& commanded);

  private:
    int wholeTicks_;
    double fraction_;
    std::vector<Vec2> ring_;  // the last wholeTicks_ + 2 commands; a robot stands still before its first
    std::size_t newest_ = 0;
};

}  // namespace swarm::core
