#include "swarm/sim/simulation.hpp"

#include <algorithm>
#include <numbers>

#include "swarm/core/dynamics.hpp"

namespace swarm::sim {

using core::Vec2;

namespace {

constexpr int kPlacementTries = 1000;

Vec2 randomInsidePoint(const std::vector<core::Cell>& cells, core::Rng& rng) {
    const core::Cell cell = cells[rng.below(cells.size())];
    return {cell.col + rng.uniform01(), cell.row + rng.uniform01()};
}

}  // namespace

std::vector<Vec2> initialPositions(const config::ScenarioSpec& spec, core::Rng& rng) {
    using Kind = config::Placement::Kind;
    if (spec.placement.kind == Kind::Explicit) {
        return spec.placement.positions;
    }
    const std::vector<core::Cell> cells = spec.map.insideCells();
    std::vector<Vec2> positions;
    positions.reserve(spec.agents);
    if (spec.placement.kind == Kind::Random) {
        for (int i = 0; i < spec.agents; ++i) {
            positions.push_back(randomInsidePoint(cells, rng));
        }
        return positions;
    }
    // Concentrated: uniform in a disc, kept inside the area where the disc allows it.
    const Vec2 centre = spec.placement.centre.value_or(randomInsidePoint(cells, rng));
    const double radius = spec.placement.radiusCells;
    for (int i = 0; i < spec.agents; ++i) {
        Vec2 p = centre;
        for (int attempt = 0; attempt < kPlacementTries; ++attempt) {
            const double r = radius * std::sqrt(rng.uniform01());
            const double angle = rng.uniform(0.0, 2.0 * std::numbers::pi);
            p = centre + r * Vec2(std::cos(angle), std::sin(angle));
            if (spec.map.insideAt(p)) {
                break;
            }
        }
        positions.push_back(p);
    }
    return positions;
}

Simulation::Simulation(const config::ScenarioSpec& spec)
    : spec_(spec),
      law_(spec.dvf),
      area_(spec.map),
      boundary_(area_),
      worldRng_(spec.seed, kWorldStream),
      index_(spec.map.width(), spec.map.height(), spec.dvf.perceptionCells) {
    const std::vector<Vec2> start = initialPositions(spec, worldRng_);
    const std::size_t n = start.size();
    robots_.reserve(n);
    robotRngs_.reserve(n);
    actuators_.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        robots_.emplace_back(static_cast<std::uint32_t>(i), start[i], spec.dvf);
        robotRngs_.emplace_back(spec.seed, i);
        actuators_.emplace_back(spec.noise.actuatorDelayTicks);
    }
    alive_.assign(n, true);
    surroundingsChanged_.assign(n, false);
    if (spec.link.any()) {
        links_.resize(n);
        inFlight_.resize(n);
        heard_.resize(n);
    }
    headings_.assign(n, Vec2::Zero());
    finished_ = n == 0;
}

ScheduledChanges applyScheduledChanges(const config::ScenarioSpec& spec, int now, core::AreaGrid& area,
                                       std::vector<bool>& alive, core::Rng& worldRng) {
    ScheduledChanges changes;
    if (spec.dynamics.isEventTick(now)) {
        for (int s = 0; s < spec.dynamics.stepsPerEvent; ++s) {
            const auto step = core::spreadArea(area, spec.dynamics.growProbability,
                                               spec.dynamics.shrinkProbability, worldRng);
            changes.changedCells.insert(changes.changedCells.end(), step.begin(), step.end());
        }
    }
    for (const config::Failure& failure : spec.failures) {
        if (failure.tick != now) {
            continue;
        }
        changes.failuresApplied = true;
        for (const std::uint32_t id : failure.ids) {
            alive[id] = false;
        }
        for (int k = 0; k < failure.count; ++k) {
            std::vector<std::size_t> living;
            for (std::size_t i = 0; i < alive.size(); ++i) {
                if (alive[i]) {
                    living.push_back(i);
                }
            }
            if (living.empty()) {
                break;
            }
            alive[living[worldRng.below(living.size())]] = false;
        }
    }
    return changes;
}

void Simulation::applySchedule(int now) {
    // A healed partition concerns everyone: robots may now hear neighbours they could not.
    std::fill(surroundingsChanged_.begin(), surroundingsChanged_.end(),
              core::anyHeals(spec_.partitions, now));
    const ScheduledChanges changes = applyScheduledChanges(spec_, now, area_, alive_, worldRng_);
    const std::vector<core::Cell>& changed = changes.changedCells;
    if (changed.empty()) {
        return;
    }
    boundary_ = core::BoundaryField(area_);
    ++areaVersion_;
    const double reachSq = spec_.dvf.perceptionCells * spec_.dvf.perceptionCells;
    for (std::size_t i = 0; i < robots_.size(); ++i) {
        const Vec2& p = robots_[i].position();
        surroundingsChanged_[i] =
            surroundingsChanged_[i] || std::any_of(changed.begin(), changed.end(), [&](const core::Cell& c) {
                return (core::AreaGrid::centre(c) - p).squaredNorm() <= reachSq;
            });
    }
}

void Simulation::observe(std::size_t i, int now, std::vector<core::Perceived>& out) {
    out.clear();
    const Vec2& self = positions_[i];
    const double sigma = spec_.noise.rangeNoiseFactor * spec_.dvf.perceptionCells;
    core::Rng& rng = robotRngs_[i];
    const auto selfId = static_cast<std::uint32_t>(i);
    const auto perceive = [&](std::uint32_t id, const Vec2& pos) {
        const Vec2 seen = sigma > 0 ? core::perturbRange(self, pos, sigma, rng) : pos;
        if ((seen - self).norm() <= spec_.dvf.perceptionCells) {
            out.push_back({id, seen});
        }
    };
    if (!spec_.link.any()) {
        index_.forEachWithin(self, spec_.dvf.perceptionCells, [&](std::uint32_t j) {
            if (j != i && alive_[j] && !core::anyCuts(spec_.partitions, now, selfId, j)) {
                perceive(j, positions_[j]);
            }
        });
        return;
    }
    // Every neighbour in range sends this tick's beacon to us over its own link, as the agents do.
    const double nowMs = now * spec_.tickMs;
    index_.forEachWithin(self, spec_.dvf.perceptionCells, [&](std::uint32_t j) {
        if (j == i || !alive_[j] || core::anyCuts(spec_.partitions, now, selfId, j)) {
            return;
        }
        const auto sent = links_[i][j].transmit((positions_[j] - self).norm(), spec_.link, rng);
        if (sent.delivered) {
            inFlight_[i].push_back({j, positions_[j], now, nowMs + sent.delayMs});
        }
    });
    // What has arrived by now replaces what we held, unless an older beacon overtook a newer one.
    auto& held = heard_[i];
    auto& flight = inFlight_[i];
    std::size_t kept = 0;
    for (const InFlight& beacon : flight) {
        if (beacon.arrivalMs > nowMs) {
            flight[kept++] = beacon;
            continue;
        }
        auto [it, fresh] = held.try_emplace(beacon.from);
        if (fresh || beacon.sentTick > it->second.sentTick) {
            it->second = {beacon.pos, beacon.sentTick, now};
        }
    }
    flight.resize(kept);
    // A neighbour silent for longer than stale_ticks is forgotten, like an agent forgets it.
    for (auto it = held.begin(); it != held.end();) {
        if (now - it->second.heardTick > spec_.noise.staleTicks) {
            it = held.erase(it);
        } else {
            perceive(it->first, it->second.pos);
            ++it;
        }
    }
}

bool Simulation::step() {
    if (finished_) {
        return false;
    }
    const int now = tick_ + 1;
    applySchedule(now);

    // Everyone decides from the positions at the start of the tick, then everyone moves.
    positions_.resize(robots_.size());
    for (std::size_t i = 0; i < robots_.size(); ++i) {
        positions_[i] = robots_[i].position();
    }
    index_.rebuild(positions_);
    std::vector<core::Perceived> perceived;
    for (std::size_t i = 0; i < robots_.size(); ++i) {
        if (alive_[i]) {
            observe(i, now, perceived);
            headings_[i] =
                robots_[i].decide(perceived, area_, boundary_, law_, surroundingsChanged_[i], robotRngs_[i]);
        }
    }
    bool allConverged = true;
    for (std::size_t i = 0; i < robots_.size(); ++i) {
        if (alive_[i]) {
            robots_[i].move(spec_.dvf.speedCellsPerTick * actuators_[i].execute(headings_[i]));  // Eq. 11
            allConverged = allConverged && robots_[i].converged();
        }
    }
    tick_ = now;

    const bool countable = allConverged && now >= spec_.lastScheduledChangeTick() && aliveCount() > 0;
    if (!countable) {
        convergenceTick_.reset();
    } else if (!convergenceTick_) {
        convergenceTick_ = now;
    }
    finished_ = (convergenceTick_ && spec_.stopAtConvergence) || tick_ >= spec_.maxTicks || aliveCount() == 0;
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
    for (const core::DvfRobot& r : robots_) {
        sum += r.distanceMoved();
    }
    return sum;
}

core::PlacementMetrics Simulation::measure() const {
    const std::vector<Vec2> positions = alivePositions();
    return core::measurePlacement(area_, positions, spec_.rCovCells);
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

record::RunRecord runScenario(const config::ScenarioSpec& spec, bool recordSeries,
                              const std::function<void(const Simulation&)>& afterTick) {
    Simulation sim(spec);
    record::RunRecord record;
    // The series, every robot's state and each version of the area, after every tick.
    const auto recordTick = [&] {
        if (!recordSeries || (!record.series.empty() && record.series.back().tick == sim.tick())) {
            return;
        }
        record.series.push_back(sim.sample());
        record.frames.push_back(sim.frame());
        if (record.areas.empty() || record.areas.back().version != sim.areaVersion()) {
            record.areas.push_back({sim.tick(), sim.areaVersion(), sim.area()});
        }
    };
    recordTick();
    while (sim.step()) {
        recordTick();
        if (afterTick) {
            afterTick(sim);
        }
    }
    recordTick();
    record::RunSummary& s = record.summary;
    s.scenario = spec.name;
    s.mode = "sim";
    s.seed = spec.seed;
    s.agents = static_cast<int>(sim.robots().size());
    s.alive = sim.aliveCount();
    s.rCovCells = spec.rCovCells;
    s.tickMs = spec.tickMs;
    s.ticks = sim.tick();
    s.convergenceTick = sim.convergenceTick();
    s.totalDistance = sim.totalDistance();
    s.final = sim.measure();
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
