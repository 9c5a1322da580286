#pragma once
/// The Dynamic Virtual Force step (Kuang et al., Symmetry 2025, Sec. 3.2–3.5) as pure functions plus
/// the small per-robot state the paper's Algorithms 1 and 2 carry between ticks.
///
/// Units: distances in cells, time in ticks. Every interpretation of the paper is explained in
/// docs/algorithm.md; the equation numbers below are the paper's.

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "swarm/core/area_grid.hpp"
#include "swarm/core/boundary.hpp"
#include "swarm/core/controller.hpp"
#include "swarm/core/rng.hpp"

namespace swarm::core {

/// Table 1 of the paper, plus the choices it leaves open. The speed V and the range d_max are the robot's
/// (RobotParams): DVF moves at the top speed (Eq. 11) and perceives as far as the robot does.
struct DvfParams {
    double forceBase = 0.6;         ///< a in (0, 1): base of the log force law (Eq. 8, 9).
    double dAlphaStepCells = 1.0;   ///< Δt: growth of d_α per tick while no neighbour is perceived.
    double epsilonCells = 0.5;      ///< ε: convergence threshold on |M_α| (Eq. 14), cells.
    int historyMoves = 10;          ///< q: moves summed into M_α (Eq. 13).
    double densityLambda = 5.0;     ///< λ > 1: force ratio between adjacent density levels (Eq. 12).
    bool holdWhenConverged = true;  ///< Algorithm 2: a converged robot stops until its area changes.

    const char* name() const { return "dvf"; }
    std::unique_ptr<Controller> make(const RobotParams& robot) const;
};

/// Constants derived once from DvfParams, so the per-tick force loop does no log(a), and no pow() on the
/// density levels maps use. Small: every robot holds one.
class ForceLaw {
  public:
    explicit ForceLaw(const DvfParams& params);

    /// Eq. 12 relative to level 1: (1/λ)^(k − 1) for density level k. Level 0 is treated as 1.
    double densityScale(AreaGrid::Level level) const;
    /// Eq. 8/9 magnitude: log_a(d / d_α) for d < d_α, else 0. Positive (repulsive) for a in (0,1).
    double magnitude(double distance, double dAlpha) const;

  private:
    double inverseLogBase_;
    double inverseLambda_;
    // Levels up to 7 cover every map here; a higher one costs a pow() per use.
    std::array<double, 8> scale_{};
};

struct ForceResult {
    Vec2 force = Vec2::Zero();  ///< F (Eq. 10).
    double dAlpha = 0.0;        ///< d_α used this tick (Eq. 7).
    int neighbours = 0;         ///< robots perceived within d_max.
    int repellers = 0;          ///< of them, robots closer than d_α (the ones that push).
    bool boundaryActs = false;  ///< whether a boundary point pushed this robot (Eq. 9).
    Vec2 boundaryPoint = Vec2::Zero();
};

/// Algorithm 1: the dynamic virtual force on a robot at `self` that perceives up to `dMaxCells`.
/// `neighbours` are the robots it perceives (any farther than d_max are ignored); `previousDAlpha`
/// is kept when nobody is perceived (grown by Δt up to d_max). `rng` only breaks the tie of two
/// robots at the same point. Each repulsion is scaled by the density level under its source (Eq. 12);
/// the boundary force by the level under the robot itself. When `repellerIds` is given, it receives
/// the ids of the robots that pushed.
ForceResult computeForce(const Vec2& self, double previousDAlpha, std::span<const Perceived> neighbours,
                         const AreaGrid& grid, const BoundaryField& boundary, const ForceLaw& law,
                         const DvfParams& params, double dMaxCells, Rng& rng,
                         std::vector<std::uint32_t>* repellerIds = nullptr);

/// The unit direction a robot is commanded to move (Eq. 11's θ), or zero to stand still.
/// Inside the area it follows F; a robot outside the area (or on an obstacle) heads for the centre of
/// the nearest inside cell instead, since no force of the paper would bring it back.
Vec2 commandedHeading(const Vec2& self, const ForceResult& force, const AreaGrid& grid);

/// The last q moves of a robot and their sum M_α (Eq. 13), for the convergence rule (Eq. 14).
class MoveHistory {
  public:
    explicit MoveHistory(int capacity) : moves_(static_cast<std::size_t>(capacity), Vec2::Zero()) {}

    void push(const Vec2& move);
    void clear();
    /// |M_α| <= ε once q moves have been recorded.
    bool converged(double epsilon) const { return count_ == moves_.size() && sum_.norm() <= epsilon; }
    const Vec2& sum() const { return sum_; }

  private:
    std::vector<Vec2> moves_;
    std::size_t next_ = 0;
    std::size_t count_ = 0;
    Vec2 sum_ = Vec2::Zero();
};

/// DVF as a controller (Algorithm 2): the force of Algorithm 1 at the top speed (Eq. 11), held once the
/// last q moves sum to at most ε (Eq. 13, 14) until the robot's surroundings change.
class DvfController final : public Controller {
  public:
    DvfController(const DvfParams& params, const RobotParams& robot);

    /// Speed times the commanded heading, or zero while held. A held robot is released when its
    /// surroundings changed, when it is outside the area, or when a robot that repelled it at convergence
    /// is no longer perceived at all.
    Vec2 decide(const RobotView& view, Rng& rng) override;
    void moved(const Vec2& displacement) override;
    bool converged() const override { return converged_; }
    /// d_α first.
    Broadcast broadcast() const override { return {dAlpha_, 0.0, 0.0, 0.0}; }

    double dAlpha() const { return dAlpha_; }
    /// The force of the last tick the robot was not held.
    const ForceResult& lastForce() const { return lastForce_; }

  private:
    DvfParams params_;
    RobotParams robot_;
    ForceLaw law_;
    double dAlpha_;
    bool converged_ = false;
    std::vector<std::uint32_t> repellerIds_;             // this tick's
    std::vector<std::uint32_t> repellersAtConvergence_;  // sorted
    MoveHistory history_;
    ForceResult lastForce_;
};

}  // namespace swarm::core
