#pragma once
/// The worked example of docs/controllers.md ("Your own controller"): dispersion. A robot moves straight away
/// from its nearest neighbour at its top speed while that neighbour is closer than `spacing`; with nobody
/// that close it stands. Robots started in a heap so spread until each is `spacing` from the next, which is
/// how Howard, Matarić and Sukhatme (2002) deploy a swarm before it covers; it knows no density and no
/// boundary beyond not driving through it.

#include <memory>

#include "swarm/core/baselines.hpp"

namespace swarm::core {

struct DisperseParams {
    double spacingCells = 10.0;  ///< a robot stands once no neighbour is closer than this
    SettleParams settle;

    const char* name() const { return "disperse"; }
    std::unique_ptr<Controller> make(const RobotParams& robot) const;
};

class DisperseController final : public SettlingController<DisperseParams> {
  public:
    using SettlingController::SettlingController;
    Vec2 decide(const RobotView& view, Rng& rng) override;
};

}  // namespace swarm::core
