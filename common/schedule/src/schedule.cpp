#include "swarm/schedule/schedule.hpp"

#include <cmath>
#include <numbers>
#include <optional>

#include "swarm/core/dynamics.hpp"

namespace swarm::schedule {

using core::Vec2;

namespace {

constexpr int kPlacementTries = 1000;

}  // namespace

Vec2 randomInsidePoint(const core::InsideCellRanks& cells, core::Rng& rng) {
    const std::optional<core::Cell> cell =
        cells.count() > 0 ? cells.at(rng.below(cells.count())) : std::nullopt;
    if (!cell) {
        return {0.0, 0.0};
    }
    return {cell->col + rng.uniform01(), cell->row + rng.uniform01()};
}

std::vector<Vec2> initialPositions(const config::ScenarioSpec& spec, core::Rng& rng) {
    using Kind = config::Placement::Kind;
    if (spec.placement.kind == Kind::Explicit) {
        return spec.placement.positions;
    }
    const core::InsideCellRanks cells(spec.map);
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
        // A disc that reaches past the map's edge can leave a robot off the map after every try: it starts
        // on the inside cell nearest to where it fell instead (a position off the map is none at all).
        if (!spec.map.contains(core::AreaGrid::cellAt(p))) {
            if (const auto nearest = spec.map.nearestInside(p)) {
                p = core::AreaGrid::centre(*nearest);
            }
        }
        positions.push_back(p);
    }
    return positions;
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

}  // namespace swarm::schedule
