#pragma once
/// What a scenario does to its world by itself, as a pure function of the scenario, the seed and the tick:
/// where the robots start, how the area spreads and which robots fail. The simulator, swarm-world and
/// swarm-agent (its start) all call these, so that the world evolves identically in `swarm sim` and in
/// `swarm run`, and a restarted world replays it exactly.

#include <cstdint>
#include <vector>

#include "swarm/config/scenario.hpp"
#include "swarm/core/area_grid.hpp"
#include "swarm/core/rng.hpp"

namespace swarm::schedule {

/// The random stream of the world (placement, spreading, failures); robots use their ids as streams.
inline constexpr std::uint64_t kWorldStream = 1ULL << 40;

/// A point drawn uniformly from the area's inside cells (a cell, then a point in it). A map with no inside
/// cell has none to give (core::loadPgm refuses such a map, and an agent one from the world): the map's
/// corner.
core::Vec2 randomInsidePoint(const core::InsideCellRanks& cells, core::Rng& rng);

/// Initial positions for a scenario's placement (Table 2's Random, Concentrate, or an explicit list).
std::vector<core::Vec2> initialPositions(const config::ScenarioSpec& spec, core::Rng& worldRng);

/// What the scenario's schedule changed at one tick.
struct ScheduledChanges {
    std::vector<core::Cell> changedCells;  ///< area cells that joined or left (Sec. 3.3)
    bool failuresApplied = false;          ///< a failure entry fired at this tick (Sec. 4.3)
};

/// Applies tick `now`'s area spreading to `area` and its failures to `alive` (robot id -> alive),
/// drawing from `worldRng`.
ScheduledChanges applyScheduledChanges(const config::ScenarioSpec& spec, int now, core::AreaGrid& area,
                                       std::vector<bool>& alive, core::Rng& worldRng);

}  // namespace swarm::schedule
