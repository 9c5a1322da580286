#include "swarm/agent/start_position.hpp"

#include "swarm/schedule/schedule.hpp"

namespace swarm::agent {

core::Vec2 startPosition(const config::ScenarioSpec& spec, std::uint32_t id) {
    if (id < static_cast<std::uint32_t>(spec.agents)) {
        core::Rng worldRng(spec.seed, schedule::kWorldStream);
        return schedule::initialPositions(spec, worldRng)[id];
    }
    core::Rng rng(spec.seed, id);
    return schedule::randomInsidePoint(core::InsideCellRanks(spec.map), rng);
}

}  // namespace swarm::agent
