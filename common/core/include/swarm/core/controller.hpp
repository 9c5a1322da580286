#pragma once
/// One robot, two worlds: the interface every coverage algorithm implements, and the robot that a driver
/// (the simulator, or an agent process) moves with it. A controller only decides; the driver owns where the
/// robot is, its actuator and how far it went, so the same controller runs unchanged in both worlds.
///
/// Units: cells and ticks.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "swarm/core/area_grid.hpp"
#include "swarm/core/boundary.hpp"
#include "swarm/core/noise.hpp"
#include "swarm/core/pheromone.hpp"
#include "swarm/core/rng.hpp"

namespace swarm::core {

/// What every robot of a swarm is, whatever controls it.
struct RobotParams {
    double perceptionCells = 20.0;   ///< d_max: how far a robot perceives others and the area, cells
    double speedCellsPerTick = 0.2;  ///< top speed (the paper's V), cells per tick
};

/// What a controller broadcasts with each beacon besides position and convergence (DVF: d_α first).
using Broadcast = std::array<double, 4>;

/// A robot as another robot perceives it: its id and (possibly noisy, possibly stale) position.
struct Perceived {
    std::uint32_t id = 0;
    Vec2 pos = Vec2::Zero();
};

/// What one robot knows when it decides a tick.
struct RobotView {
    std::uint32_t id = 0;
    Vec2 position = Vec2::Zero();
    std::span<const Perceived> neighbours;  ///< those it perceives this tick (none beyond its range)
    const AreaGrid& map;
    const BoundaryField& boundary;  ///< the nearest boundary point of the area
    /// The area within range changed since the last tick, or a network partition healed (it may now
    /// hear robots it could not): a robot that holds still should look again.
    bool surroundingsChanged = false;
    /// The pheromone the robots share (BAPS); nullptr in a run without one.
    const PheromoneField* pheromone = nullptr;
};

/// The unit heading toward the centre of the inside cell nearest to `self`, for a robot outside the area
/// (or on an obstacle), which no force of the coverage methods would bring back; zero when the area is empty.
Vec2 headingIntoArea(const Vec2& self, const AreaGrid& map);
/// A robot cannot drive through the area's edge or into an obstacle (a wall stops it): `step` from
/// `position` halved until it ends inside, up to four times, else zero: the robot stands.
Vec2 stopAtWall(const Vec2& position, Vec2 step, const AreaGrid& map);
/// `step` from `position` (on the map), shortened along its direction to end on `map`; itself when it does.
Vec2 stopAtMapEdge(const Vec2& position, const Vec2& step, const AreaGrid& map);
/// What is wrong with robot `id` standing at `position` on `map`: not a number, or off the map. No controller
/// should ever get there; a run that does stops with this message rather than measure it (issue 28).
std::optional<std::string> positionFault(std::uint32_t id, const Vec2& position, const AreaGrid& map);

class Controller {
  public:
    virtual ~Controller() = default;
    /// This tick's commanded displacement, cells (the driver clamps it to the robot's top speed).
    /// `rng` is the robot's own stream.
    virtual Vec2 decide(const RobotView& view, Rng& rng) = 0;
    /// The displacement the actuator really made this tick (after its delay).
    virtual void moved(const Vec2& displacement) = 0;
    /// Converged: the controller holds the robot (or would) until its surroundings change.
    virtual bool converged() const = 0;
    /// What the robot's beacons carry for its neighbours' controllers.
    virtual Broadcast broadcast() const = 0;
};

/// One robot as a driver moves it: its position, its actuator's delay, the distance it went, and the
/// controller that decides its moves.
class Robot {
  public:
    /// `lastMove`: the displacement of the tick before (a robot taken back by a restarted process).
    Robot(std::uint32_t id, const Vec2& start, const RobotParams& params,
          std::unique_ptr<Controller> controller, double actuatorDelayTicks,
          const Vec2& lastMove = Vec2::Zero());

    /// The controller's command for this tick, clamped to the top speed.
    Vec2 decide(std::span<const Perceived> neighbours, const AreaGrid& map, const BoundaryField& boundary,
                bool surroundingsChanged, Rng& rng, const PheromoneField* pheromone = nullptr);
    /// Executes a command through the actuator's delay: the robot moves by what the actuator did this tick,
    /// cut short at the edge of `map` (nothing lies beyond it; DVF, which does not stop at the area's edge,
    /// drove a fast robot off a small map: found by bench/fuzz.sh).
    void move(const Vec2& command, const AreaGrid& map);

    std::uint32_t id() const { return id_; }
    const Vec2& position() const { return position_; }
    /// The displacement of the last tick, cells.
    const Vec2& lastMove() const { return lastMove_; }
    double distanceMoved() const { return distance_; }
    bool converged() const { return controller_->converged(); }
    const Controller& controller() const { return *controller_; }

  private:
    std::uint32_t id_;
    Vec2 position_;
    RobotParams params_;
    std::unique_ptr<Controller> controller_;
    ActuatorDelay actuator_;
    Vec2 lastMove_;
    double distance_ = 0.0;
};

}  // namespace swarm::core
