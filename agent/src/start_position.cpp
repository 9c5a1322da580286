#include "swarm/agent/start_position.hpp"

#include "swarm/schedule/schedule.hpp"

namespace swarm::agent {

core::Vec2 startPosition(const config::ScenarioSpec& spec, std::uint32_t id) {
    if (id < static_cast<std::uint32_t>(spec.agents)) {
        core::Rng worldRng(spec.seed, schedule::kWorldStream);
        return schedule::initialPositions(spec, worldRng)[id];
    }
    core::Rng rng(spec.seed, id);
    const auto cells = spec.map.insideCells();
    const core::Cell c = cells[rng.below(cells.size())];
    return {c.col + rng.uniform01(), c.row + rng.uniform01()};
}

}  // namespace swarm::agent
