#pragma once
/// The single-process, deterministic simulator: every robot runs the core's DvfRobot, perceiving the
/// others through the same observation model (range noise, lost and stale observations, actuator
/// delay) that the agent processes apply to real beacons. Same scenario and seed, same result, bit
/// for bit.

#include <functional>
#include <map>
#include <optional>
#include <unordered_map>
#include <vector>

#include "swarm/config/scenario.hpp"
#include "swarm/core/boundary.hpp"
#include "swarm/core/dvf.hpp"
#include "swarm/core/link_model.hpp"
#include "swarm/core/metrics.hpp"
#include "swarm/core/noise.hpp"
#include "swarm/core/rng.hpp"
#include "swarm/core/spatial_index.hpp"
#include "swarm/record/run_record.hpp"

namespace swarm::sim {

/// The random stream of the world (placement, spreading, failures); robots use their ids as streams.
inline constexpr std::uint64_t kWorldStream = 1ULL << 40;

/// Initial positions for a scenario's placement (Table 2's Random, Concentrate, or an explicit list).
std::vector<core::Vec2> initialPositions(const config::ScenarioSpec& spec, core::Rng& worldRng);

/// What the scenario's schedule changed at one tick.
struct ScheduledChanges {
    std::vector<core::Cell> changedCells;  ///< area cells that joined or left (Sec. 3.3)
    bool failuresApplied = false;          ///< a failure entry fired at this tick (Sec. 4.3)
};

/// Applies tick `now`'s area spreading to `area` and its failures to `alive` (robot id -> alive),
/// drawing from `worldRng`. The simulator and swarm-world both call this, so that the world evolves
/// identically in both.
ScheduledChanges applyScheduledChanges(const config::ScenarioSpec& spec, int now, core::AreaGrid& area,
                                       std::vector<bool>& alive, core::Rng& worldRng);

class Simulation {
  public:
    explicit Simulation(const config::ScenarioSpec& spec);

    /// Advances one tick; false once the run is over (converged with stop_at_convergence, tick
    /// limit reached, or no robot left).
    bool step();
    bool finished() const { return finished_; }
    int tick() const { return tick_; }
    /// The tick since which every alive robot has been converged, counted only after the last
    /// scheduled change of the world; nothing while the swarm is not converged.
    std::optional<int> convergenceTick() const { return convergenceTick_; }

    const core::AreaGrid& area() const { return area_; }
    /// Every robot's position and state now.
    record::Frame frame() const;
    int areaVersion() const { return areaVersion_; }
    const std::vector<core::DvfRobot>& robots() const { return robots_; }
    bool alive(std::size_t i) const { return alive_[i]; }
    std::vector<core::Vec2> alivePositions() const;
    int aliveCount() const;
    int convergedCount() const;
    double totalDistance() const;

    /// The metrics of the current placement.
    core::PlacementMetrics measure() const;
    record::TickSample sample() const;

  private:
    /// The newest beacon a robot holds of one neighbour (only with a link model).
    struct Heard {
        core::Vec2 pos;
        int sentTick;
        int heardTick;
    };
    /// A beacon on its way over a link with latency.
    struct InFlight {
        std::uint32_t from;
        core::Vec2 pos;
        int sentTick;
        double arrivalMs;
    };

    void applySchedule(int now);
    void observe(std::size_t i, int now, std::vector<core::Perceived>& out);

    config::ScenarioSpec spec_;
    core::ForceLaw law_;
    core::AreaGrid area_;
    core::BoundaryField boundary_;
    int areaVersion_ = 0;
    core::Rng worldRng_;
    std::vector<core::DvfRobot> robots_;
    std::vector<core::Rng> robotRngs_;
    std::vector<core::ActuatorDelay> actuators_;
    std::vector<bool> alive_;
    std::vector<bool> surroundingsChanged_;
    // Per receiving robot, only with a link model: its links, the beacons in flight to it, what it holds.
    std::vector<std::unordered_map<std::uint32_t, core::Link>> links_;
    std::vector<std::vector<InFlight>> inFlight_;
    std::vector<std::map<std::uint32_t, Heard>> heard_;
    std::vector<core::Vec2> positions_;  // scratch: positions at the start of the tick
    std::vector<core::Vec2> headings_;   // scratch: this tick's commands
    core::SpatialIndex index_;
    int tick_ = 0;
    bool finished_ = false;
    std::optional<int> convergenceTick_;
};

/// Runs a scenario to its end. With `recordSeries`, records the metrics, every robot's state and the area
/// (each version) after every tick. `afterTick` (when set) is called after every tick, e.g. for progress.
record::RunRecord runScenario(const config::ScenarioSpec& spec, bool recordSeries,
                              const std::function<void(const Simulation&)>& afterTick = {});

}  // namespace swarm::sim
