#pragma once
/// The coverage methods the paper compares DVF with (Sec. 4.9, Table 8), as controllers: VFA (Zou and
/// Chakrabarty 2003), OAVFA (Rout and Roy 2016) and K-means-DCC (Yu et al. 2021), whose step with a window of
/// one tick is Lloyd's step toward the centroid of the robot's Voronoi cell (CVT), and BAPS (Na et al. 2021),
/// which needs the pheromone field its driver shares among the robots (pheromone.hpp). Each reading of its
/// paper and every constant the papers leave open is in docs/controllers.md.
///
/// All of them converge, and hold, by the rule DVF uses (Eq. 13, 14): the last q moves sum to at most ε; a
/// held robot moves again when its surroundings change or when it finds itself outside the area. Units:
/// cells.

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include "swarm/core/controller.hpp"
#include "swarm/core/dvf.hpp"

namespace swarm::core {

/// When a robot counts as converged, and whether it then holds still.
struct SettleParams {
    double epsilonCells = 0.5;  ///< ε: bound on the sum of the last q moves
    int historyMoves = 10;      ///< q
    bool holdWhenConverged = true;
};

/// The convergence and hold rule the baselines share.
class Settling {
  public:
    explicit Settling(const SettleParams& params) : params_(params), history_(params.historyMoves) {}
    /// True while the robot holds still this tick. A change of its surroundings, being outside the area, or a
    /// neighbour that was within `nearCells` at convergence no longer perceived releases it.
    bool holds(const RobotView& view, double nearCells);
    void moved(const Vec2& displacement);
    bool converged() const { return converged_; }

  private:
    SettleParams params_;
    MoveHistory history_;
    bool converged_ = false;
    std::vector<std::uint32_t> lastNear_;           // sorted ids of this tick's close neighbours
    std::vector<std::uint32_t> nearAtConvergence_;  // sorted
};

/// What the baselines share: their parameters (`Params`, with its `settle`) and the robot's, the convergence
/// and hold rule, and nothing to broadcast. A baseline inherits this constructor and writes only decide().
template <typename Params>
class SettlingController : public Controller {
  public:
    SettlingController(const Params& params, const RobotParams& robot)
        : settling_(params.settle), params_(params), robot_(robot) {}
    void moved(const Vec2& displacement) final { settling_.moved(displacement); }
    bool converged() const final { return settling_.converged(); }
    Broadcast broadcast() const final { return {}; }

  protected:
    Settling settling_;
    Params params_;
    RobotParams robot_;
};

/// VFA, and OAVFA with `obstacleRepulsion` > 0.
struct VirtualForceParams {
    double thresholdCells = 14.0;  ///< d_th: the spacing the forces settle at
    double attraction = 1.0;       ///< w_A: attraction per cell beyond d_th
    /// w_R: repulsion w_R / d below d_th. 3 d_th: at the threshold it is 3, half the strongest attraction one
    /// neighbour can exert within a range of 20 (docs/controllers.md).
    double repulsion = 42.0;
    /// OAVFA's w_O: the nearest boundary point (edge or obstacle) closer than d_th / 2 pushes with w_O / d.
    /// 0: plain VFA, which knows no obstacles.
    double obstacleRepulsion = 0.0;
    SettleParams settle;

    const char* name() const { return obstacleRepulsion > 0 ? "oavfa" : "vfa"; }
    std::unique_ptr<Controller> make(const RobotParams& robot) const;
};

/// The virtual force of VFA (and OAVFA) on a robot at `self`, from the neighbours within `rangeCells`.
Vec2 virtualForce(const Vec2& self, std::span<const Perceived> neighbours, const BoundaryField& boundary,
                  const VirtualForceParams& params, double rangeCells);

/// VFA / OAVFA: moves along the virtual force, by the force in cells (at most the top speed, so that it slows
/// down near its equilibrium). A robot outside the area heads for the nearest inside cell, as under DVF.
class VirtualForceController final : public SettlingController<VirtualForceParams> {
  public:
    using SettlingController::SettlingController;
    Vec2 decide(const RobotView& view, Rng& rng) override;
};

/// K-means-DCC: the robot moves toward the density-weighted centroid of the area cells nearest to it.
struct KMeansDccParams {
    /// The sliding window: the robot's target is the mean of the centroids of the last `windowTicks` ticks.
    /// 1 is Lloyd's algorithm, the CVT step.
    int windowTicks = 5;
    double gain = 1.0;  ///< the Laplacian control's k: the step is k · (target − position), at most the speed
    SettleParams settle;

    const char* name() const { return "kmeans-dcc"; }
    std::unique_ptr<Controller> make(const RobotParams& robot) const;
};

/// The centroid, weighted by density level, of the inside cells within `rangeCells` of `self` that are
/// nearer to it than to every neighbour (its Voronoi cell as far as it perceives); nothing when no such cell.
std::optional<Vec2> localCentroid(const Vec2& self, std::span<const Perceived> neighbours,
                                  const AreaGrid& map, double rangeCells);

class KMeansDccController final : public SettlingController<KMeansDccParams> {
  public:
    using SettlingController::SettlingController;
    Vec2 decide(const RobotView& view, Rng& rng) override;

  private:
    std::deque<Vec2> window_;  // the last centroids
};

/// BAPS: down the gradient of the pheromone the robots lay.
struct BapsParams {
    PheromoneParams field;
    double senseCells = 3.0;  ///< how far around itself a robot reads the pheromone
    /// The robot stands while the gradient is below this many deposits per cell: else the trail it leaves
    /// behind pushes it on for ever.
    double standBelow = 0.5;
    SettleParams settle;

    const char* name() const { return "baps"; }
    std::unique_ptr<Controller> make(const RobotParams& robot) const;
    /// The field the robots share: its driver (the simulator, or the world of a distributed run) keeps it.
    const PheromoneParams& sharedField() const { return field; }
};

/// The pheromone's gradient at `self` as the cells within `senseCells` show it: the sum over them of
/// (their level − the level under the robot) / distance, along the direction to each.
Vec2 pheromoneGradient(const Vec2& self, const PheromoneField& field, const AreaGrid& map, double senseCells);

class BapsController final : public SettlingController<BapsParams> {
  public:
    using SettlingController::SettlingController;
    /// Against the gradient at the top speed; the robot stands where the gradient is below standBelow.
    /// Without a pheromone field in the view it stands.
    Vec2 decide(const RobotView& view, Rng& rng) override;
};

}  // namespace swarm::core
