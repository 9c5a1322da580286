#pragma once
/// The Dynamic Virtual Force step (Kuang et al., Symmetry 2025, Sec. 3.2–3.5) as pure functions plus
/// the small per-robot state the paper's Algorithms 1 and 2 carry between ticks.
///
/// Units: distances in cells, time in ticks. Every interpretation of the paper is explained in
/// docs/algorithm.md; the equation numbers below are the paper's.

#include <cstdint>
#include <span>
#include <vector>

#include "swarm/core/area_grid.hpp"
#include "swarm/core/boundary.hpp"
#include "swarm/core/rng.hpp"

namespace swarm::core {

/// Table 1 of the paper, plus the choices it leaves open.
struct DvfParams {
    double speedCellsPerTick = 0.2;  ///< V: constant speed (Eq. 11), cells per tick.
    double perceptionCells = 20.0;   ///< d_max: perception range, cells.
    double forceBase = 0.6;          ///< a in (0, 1): base of the log force law (Eq. 8, 9).
    double dAlphaStepCells = 1.0;    ///< Δt: growth of d_α per tick while no neighbour is perceived.
    double epsilonCells = 0.5;       ///< ε: convergence threshold on |M_α| (Eq. 14), cells.
    int historyMoves = 10;           ///< q: moves summed into M_α (Eq. 13).
    double densityLambda = 5.0;      ///< λ > 1: force ratio between adjacent density levels (Eq. 12).
    bool holdWhenConverged = true;   ///< Algorithm 2: a converged robot stops until its area changes.
};

/// A robot as another robot perceives it: its id and (possibly noisy, possibly stale) position.
struct Perceived {
    std::uint32_t id = 0;
    Vec2 pos = Vec2::Zero();
};

/// Constants derived once from DvfParams, so the per-tick force loop does no pow() or log(a).
class ForceLaw {
  public:
    explicit ForceLaw(const DvfParams& params);

    /// Eq. 12 relative to level 1: (1/λ)^(k − 1) for density level k. Level 0 is treated as 1.
    double densityScale(AreaGrid::Level level) const { return scale_[level == 0 ? 1 : level]; }
    /// Eq. 8/9 magnitude: log_a(d / d_α) for d < d_α, else 0. Positive (repulsive) for a in (0,1).
    double magnitude(double distance, double dAlpha) const;

  private:
    double inverseLogBase_;
    std::vector<double> scale_;
};

struct ForceResult {
    Vec2 force = Vec2::Zero();  ///< F (Eq. 10).
    double dAlpha = 0.0;        ///< d_α used this tick (Eq. 7).
    int neighbours = 0;         ///< robots perceived within d_max.
    int repellers = 0;          ///< of them, robots closer than d_α (the ones that push).
    bool boundaryActs = false;  ///< whether a boundary point pushed this robot (Eq. 9).
    Vec2 boundaryPoint = Vec2::Zero();
};

/// Algorithm 1: the dynamic virtual force on a robot at `self`.
/// `neighbours` are the robots it perceives (any farther than d_max are ignored); `previousDAlpha`
/// is kept when nobody is perceived (grown by Δt up to d_max). `rng` only breaks the tie of two
/// robots at the same point. Each repulsion is scaled by the density level under its source (Eq. 12);
/// the boundary force by the level under the robot itself. When `repellerIds` is given, it receives
/// the ids of the robots that pushed.
ForceResult computeForce(const Vec2& self, double previousDAlpha, std::span<const Perceived> neighbours,
                         const AreaGrid& grid, const BoundaryField& boundary, const ForceLaw& law,
                         const DvfParams& params, Rng& rng,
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

/// One robot's controller state across ticks (Algorithm 2). The same class drives a robot in the
/// single-process simulator and in its own agent process.
class DvfRobot {
  public:
    DvfRobot(std::uint32_t id, const Vec2& start, const DvfParams& params);

    /// One control tick: the commanded unit heading (or zero). `surroundingsChanged` tells a held
    /// (converged) robot that the area within its d_max changed since the last tick, or that a network
    /// partition healed (it may now hear robots it could not). A held robot is
    /// also released when a robot that repelled it at convergence is no longer perceived at all.
    Vec2 decide(std::span<const Perceived> neighbours, const AreaGrid& grid, const BoundaryField& boundary,
                const ForceLaw& law, bool surroundingsChanged, Rng& rng);
    /// Applies the displacement the actuator really made (cells) and updates convergence.
    void move(const Vec2& displacement);

    std::uint32_t id() const { return id_; }
    const Vec2& position() const { return position_; }
    double dAlpha() const { return dAlpha_; }
    bool converged() const { return converged_; }
    double distanceMoved() const { return distance_; }
    /// The force of the last tick the robot was not held.
    const ForceResult& lastForce() const { return lastForce_; }

  private:
    std::uint32_t id_;
    Vec2 position_;
    DvfParams params_;
    double dAlpha_;
    bool converged_ = false;
    std::vector<std::uint32_t> repellerIds_;             // this tick's
    std::vector<std::uint32_t> repellersAtConvergence_;  // sorted
    double distance_ = 0.0;
    MoveHistory history_;
    ForceResult lastForce_;
};

}  // namespace swarm::core
