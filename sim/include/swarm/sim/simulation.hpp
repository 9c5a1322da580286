#pragma once
/// The single-process, deterministic simulator: every robot runs the scenario's controller, perceiving the
/// others through the same observation model (range noise, lost and stale observations, actuator
/// delay) that the agent processes apply to real beacons. Same scenario and seed, same result, bit
/// for bit.

#include <functional>
#include <optional>
#include <vector>

#include "swarm/config/scenario.hpp"
#include "swarm/core/boundary.hpp"
#include "swarm/core/controller.hpp"
#include "swarm/core/convergence.hpp"
#include "swarm/core/link_model.hpp"
#include "swarm/core/metrics.hpp"
#include "swarm/core/noise.hpp"
#include "swarm/core/perception.hpp"
#include "swarm/core/rng.hpp"
#include "swarm/core/spatial_index.hpp"
#include "swarm/record/run_record.hpp"
#include "swarm/schedule/schedule.hpp"

namespace swarm::sim {

class Simulation {
  public:
    /// The scenario at tick 0. Robots decide on up to `threads` threads; the run is the same bit for bit on
    /// any number of them.
    explicit Simulation(const config::ScenarioSpec& spec, int threads = 1);

    /// Advances one tick; false once the run is over (converged with stop_at_convergence, tick
    /// limit reached, no robot left, or a fault).
    bool step();
    /// Why the run stopped before its end: a robot moved to no position at all (core::positionFault).
    const std::optional<std::string>& fault() const { return fault_; }
    bool finished() const { return finished_; }
    int tick() const { return tick_; }
    /// The tick since which every alive robot has been converged, counted only after the last
    /// scheduled change of the world; nothing while the swarm is not converged.
    std::optional<int> convergenceTick() const { return convergence_.tick(); }

    const core::AreaGrid& area() const { return area_; }
    /// Every robot's position and state now.
    record::Frame frame() const;
    int areaVersion() const { return areaVersion_; }
    const std::vector<core::Robot>& robots() const { return robots_; }
    bool alive(std::size_t i) const { return alive_[i]; }
    /// What robot i perceives of the others, as of its last tick.
    const core::Perception& perception(std::size_t i) const { return perceptions_[i]; }
    /// The pheromone the robots share, when their controller lays one (BAPS).
    const core::PheromoneField* pheromone() const { return pheromone_ ? &*pheromone_ : nullptr; }
    std::vector<core::Vec2> alivePositions() const;
    int aliveCount() const;
    int convergedCount() const;
    double totalDistance() const;

    /// The metrics of the current placement (on the simulation's threads).
    core::PlacementMetrics measure() const;
    record::TickSample sample() const;

  private:
    void applySchedule(int now);
    void observe(std::size_t i, int now, std::vector<core::Perceived>& out);

    config::ScenarioSpec spec_;
    int threads_;
    core::AreaGrid area_;
    core::BoundaryField boundary_;
    int areaVersion_ = 0;
    core::Rng worldRng_;
    std::vector<core::Robot> robots_;
    std::vector<core::Rng> robotRngs_;
    std::vector<bool> alive_;
    std::vector<bool>
        sentBeacon_;  // with a link model: alive at the tick before, whose beacon is on the air now
    std::vector<bool> surroundingsChanged_;
    std::vector<core::Perception> perceptions_;  // per receiving robot, as each agent process has its own
    std::optional<core::PheromoneParams> pheromoneParams_;  // BAPS: the robots share a pheromone field
    std::optional<core::PheromoneField> pheromone_;
    std::vector<core::Vec2> positions_;  // scratch: positions at the start of the tick
    core::SpatialIndex index_;
    int tick_ = 0;
    bool finished_ = false;
    core::ConvergenceJudge convergence_{core::ChangeSeen::SameTick};
    std::optional<std::string> fault_;
};

/// How runScenario runs and what it records.
struct RunSettings {
    /// Record the metrics and every robot's state (metrics.csv, positions.bin) at tick 0, every
    /// `sampleEveryTicks` ticks and at the last tick, and the area each time it changes.
    bool recordSeries = false;
    int sampleEveryTicks = 1;
    int threads = 1;  ///< for the robots and the metrics; any number gives the same record
};

/// The sampling interval `swarm sim` records a swarm of `robots` at unless told: every tick up to 1,999
/// robots, then one tick in robots / 1000, at most 10 (docs/records.md, "Sampled series").
int defaultSampleEveryTicks(int robots);

/// Called after every tick with the simulation and the record so far (e.g. for progress).
using AfterTick = std::function<void(const Simulation&, const record::RunRecord&)>;

/// Runs a scenario to its end, recording what `settings` asks for.
record::RunRecord runScenario(const config::ScenarioSpec& spec, const RunSettings& settings,
                              const AfterTick& afterTick = {});

}  // namespace swarm::sim
