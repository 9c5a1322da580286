#include "swarm/agent/start_position.hpp"

#include "swarm/schedule/schedule.hpp"

namespace swarm::agent {

std::vector<core::Vec2> startPositions(const config::ScenarioSpec& spec) {
    core::Rng worldRng(spec.seed, schedule::kWorldStream);
    return schedule::initialPositions(spec, worldRng);
}

core::Vec2 startPosition(const config::ScenarioSpec& spec, std::uint32_t id) {
    if (id < static_cast<std::uint32_t>(spec.agents)) {
        return startPositions(spec)[id];
    }
    core::Rng rng(spec.seed, id);
    return schedule::randomInsidePoint(core::InsideCellRanks(spec.map), rng);
}

}  // namespace swarm::agent
