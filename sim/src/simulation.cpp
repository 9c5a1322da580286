#include "swarm/sim/simulation.hpp"

#include <algorithm>
#include <cstdint>

#include "swarm/core/parallel.hpp"

namespace swarm::sim {

using core::Vec2;

Simulation::Simulation(const config::ScenarioSpec& spec, int threads)
    : spec_(spec),
      threads_(std::max(1, threads)),
      area_(spec.map),
      boundary_(area_),
      worldRng_(spec.seed, schedule::kWorldStream),
      index_(Vec2::Zero(), spec.map.width(), spec.map.height(), spec.robot.perceptionCells) {
    const std::vector<Vec2> start = schedule::initialPositions(spec, worldRng_);
    const std::size_t n = start.size();
    robots_.reserve(n);
    robotRngs_.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        robots_.emplace_back(static_cast<std::uint32_t>(i), start[i], spec.robot,
                             core::makeController(spec.controller, spec.robot),
                             spec.noise.actuatorDelayTicks);
        robotRngs_.emplace_back(spec.seed, i);
        perceptions_.emplace_back(static_cast<std::uint32_t>(i), spec.robot, spec.noise, spec.link,
                                  spec.partitions, spec.tickMs);
    }
    alive_.assign(n, true);
    surroundingsChanged_.assign(n, false);
    pheromoneParams_ = core::sharedPheromone(spec.controller);
    if (pheromoneParams_) {
        pheromone_.emplace(area_);
    }
    finished_ = n == 0;
}

void Simulation::applySchedule(int now) {
    // A healed partition concerns everyone: robots may now hear neighbours they could not.
    std::fill(surroundingsChanged_.begin(), surroundingsChanged_.end(),
              core::anyHeals(spec_.partitions, now));
    const schedule::ScheduledChanges changes =
        schedule::applyScheduledChanges(spec_, now, area_, alive_, worldRng_);
    const std::vector<core::Cell>& changed = changes.changedCells;
    if (changed.empty()) {
        return;
    }
    boundary_ = core::BoundaryField(area_);
    ++areaVersion_;
    for (std::size_t i = 0; i < robots_.size(); ++i) {
        surroundingsChanged_[i] =
            surroundingsChanged_[i] ||
            core::changedWithin(changed, robots_[i].position(), spec_.robot.perceptionCells);
    }
}

void Simulation::observe(std::size_t i, int now, std::vector<core::Perceived>& out) {
    const Vec2& self = positions_[i];
    core::Rng& rng = robotRngs_[i];
    core::Perception& perception = perceptions_[i];
    if (!spec_.link.any()) {
        out.clear();
        index_.forEachWithin(self, spec_.robot.perceptionCells, [&](std::uint32_t j, const Vec2& position) {
            if (j != i && alive_[j]) {
                perception.senseDirectly(j, position, self, now, rng, out);
            }
        });
        return;
    }
    // Every robot in range sends the beacon of the tick before to us over its own link, as the agents do.
    index_.forEachWithin(self, spec_.robot.perceptionCells, [&](std::uint32_t j, const Vec2& position) {
        if (j != i && sentBeacon_[j]) {
            perception.offer({j, position, now - 1}, self, now, rng);
        }
    });
    perception.perceive(self, now, rng, out);
}

bool Simulation::step() {
    if (finished_) {
        return false;
    }
    const int now = tick_ + 1;
    if (spec_.link.any()) {
        sentBeacon_ =
            alive_;  // a robot failed at this tick still sent the beacon of the tick before, as an agent
    }
    applySchedule(now);

    // Everyone decides from the positions at the start of the tick (positions_ and the index hold them), so
    // a robot can move as soon as it has decided.
    positions_.resize(robots_.size());
    for (std::size_t i = 0; i < robots_.size(); ++i) {
        positions_[i] = robots_[i].position();
    }
    index_.rebuild(positions_);
    // Each robot reads the shared state and writes only its own perception, rng, controller and position.
    std::vector<std::uint8_t> convergedByWorker(static_cast<std::size_t>(threads_), 1);
    core::parallelFor(threads_, robots_.size(), [&](std::size_t begin, std::size_t end, int worker) {
        std::vector<core::Perceived> perceived;  // the thread's own: its end pointer is written per neighbour
        bool allConverged = true;
        for (std::size_t i = begin; i < end; ++i) {
            if (alive_[i]) {
                observe(i, now, perceived);
                robots_[i].move(robots_[i].decide(perceived, area_, boundary_, surroundingsChanged_[i],
                                                  robotRngs_[i], pheromone()),
                                area_);
                allConverged = allConverged && robots_[i].converged();
            }
        }
        convergedByWorker[worker] = allConverged ? 1 : 0;
    });
    const bool allConverged = std::ranges::all_of(convergedByWorker, [](std::uint8_t c) { return c == 1; });
    for (std::size_t i = 0; i < robots_.size() && !fault_; ++i) {
        if (alive_[i]) {
            fault_ = core::positionFault(robots_[i].id(), robots_[i].position(), area_);
        }
    }
    if (fault_) {
        fault_ = "tick " + std::to_string(now) + ": " + *fault_;
        finished_ = true;
        return false;
    }
    if (pheromone_) {
        // What the robots lay in this tick acts from the next one, after a step of diffusion and evaporation.
        for (std::size_t i = 0; i < robots_.size(); ++i) {
            if (alive_[i]) {
                pheromone_->deposit(robots_[i].position(), pheromoneParams_->depositPerTick, area_);
            }
        }
        pheromone_->step(*pheromoneParams_, area_);
    }
    tick_ = now;

    const int alive = aliveCount();
    convergence_.judge(now, alive, allConverged ? alive : 0, true, spec_.lastScheduledChangeTick());
    finished_ = (convergence_.tick() && spec_.stopAtConvergence) || tick_ >= spec_.maxTicks || alive == 0;
    return !finished_;
}

std::vector<Vec2> Simulation::alivePositions() const {
    std::vector<Vec2> out;
    out.reserve(robots_.size());
    for (std::size_t i = 0; i < robots_.size(); ++i) {
        if (alive_[i]) {
            out.push_back(robots_[i].position());
        }
    }
    return out;
}

int Simulation::aliveCount() const {
    return static_cast<int>(std::count(alive_.begin(), alive_.end(), true));
}

int Simulation::convergedCount() const {
    int count = 0;
    for (std::size_t i = 0; i < robots_.size(); ++i) {
        count += alive_[i] && robots_[i].converged() ? 1 : 0;
    }
    return count;
}

double Simulation::totalDistance() const {
    double sum = 0.0;
    for (const core::Robot& r : robots_) {
        sum += r.distanceMoved();
    }
    return sum;
}

core::PlacementMetrics Simulation::measure() const {
    const std::vector<Vec2> positions = alivePositions();
    return core::measurePlacement(area_, positions, spec_.rCovCells, threads_);
}

record::TickSample Simulation::sample() const {
    return {tick_, measure(), totalDistance(), convergedCount(), aliveCount(), areaVersion_};
}

record::Frame Simulation::frame() const {
    record::Frame f{tick_, {}};
    f.robots.reserve(robots_.size());
    for (std::size_t i = 0; i < robots_.size(); ++i) {
        f.robots.push_back({robots_[i].id(), robots_[i].position(), alive_[i], robots_[i].converged()});
    }
    return f;
}

int defaultSampleEveryTicks(int robots) {
    return std::clamp(robots / 1000, 1, 10);
}

namespace {

/// The metrics and every robot's state at the sampled ticks (each once), and each version of the area
/// from the tick it took effect.
class SeriesRecorder {
  public:
    SeriesRecorder(bool recording, int sampleEveryTicks, record::RunRecord& record)
        : recording_(recording), sampleEveryTicks_(sampleEveryTicks), record_(record) {}

    void afterTick(const Simulation& sim, bool last) {
        if (!recording_) {
            return;
        }
        if (record_.areas.empty() || record_.areas.back().version != sim.areaVersion()) {
            record_.areas.push_back({sim.tick(), sim.areaVersion(), sim.area()});
        }
        const bool due = sim.tick() % sampleEveryTicks_ == 0 || last;
        if (due && (record_.series.empty() || record_.series.back().tick != sim.tick())) {
            record_.series.push_back(sim.sample());
            record_.frames.push_back(sim.frame());
        }
    }

  private:
    bool recording_;
    int sampleEveryTicks_;
    record::RunRecord& record_;
};

}  // namespace

record::RunRecord runScenario(const config::ScenarioSpec& spec, const RunSettings& settings,
                              const AfterTick& afterTick) {
    Simulation sim(spec, settings.threads);
    record::RunRecord record;
    const int sampleEveryTicks = std::max(1, settings.sampleEveryTicks);
    SeriesRecorder recorder(settings.recordSeries, sampleEveryTicks, record);
    recorder.afterTick(sim, sim.finished());
    while (sim.step()) {
        recorder.afterTick(sim, false);
        if (afterTick) {
            afterTick(sim, record);
        }
    }
    recorder.afterTick(sim, true);
    record.fault = sim.fault();
    record::RunSummary& s = record.summary;
    s.scenario = spec.name;
    s.mode = "sim";
    s.controller = core::controllerName(spec.controller);
    s.controllerParameters = spec.controllerParameters;
    s.seed = spec.seed;
    s.agents = static_cast<int>(sim.robots().size());
    s.alive = sim.aliveCount();
    s.rCovCells = spec.rCovCells;
    s.tickMs = spec.tickMs;
    s.sampleEveryTicks = sampleEveryTicks;
    s.ticks = sim.tick();
    s.convergenceTick = sim.convergenceTick();
    s.totalDistance = sim.totalDistance();
    // The last tick is always sampled when recording: its measure is the final one.
    s.final = settings.recordSeries ? record.series.back().placement : sim.measure();
    s.link = spec.link;
    s.partitions = record::partitionEffects(record.series, spec.partitions);
    for (std::size_t i = 0; i < sim.robots().size(); ++i) {
        if (sim.alive(i)) {
            record.finalPositions.push_back({sim.robots()[i].id(), sim.robots()[i].position()});
        }
    }
    return record;
}

}  // namespace swarm::sim
