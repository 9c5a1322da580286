// libFuzzer target: scenario text as a user's file would hold it (bench/fuzz.sh). The map is left to the
// caller (as an agent does) so that the parser, the defaults and the validation run; a scenario they accept
// then places its robots on a small map and runs a few ticks, which must leave every robot at a position on
// the map (core::positionFault): a value the ranges let through yet breaks the run is a finding. The
// dictionary (scenario.dict) holds the values at and beyond the ranges' ends, so that it looks there.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "swarm/config/scenario.hpp"
#include "swarm/sim/simulation.hpp"

namespace {

/// 48 x 48 cells, a disc of radius 20 inside: room for the placements, edges for the forces.
swarm::core::AreaGrid smallMap() {
    swarm::core::AreaGrid map(48, 48, 0);
    for (int row = 0; row < 48; ++row) {
        for (int col = 0; col < 48; ++col) {
            if ((col - 23.5) * (col - 23.5) + (row - 23.5) * (row - 23.5) <= 400) {
                map.setLevel({row, col}, 1);
            }
        }
    }
    return map;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    auto parsed =
        swarm::config::parseScenario(text, "fuzz.textproto", {}, swarm::config::MapSource::External);
    if (!parsed) {
        return 0;
    }
    swarm::config::ScenarioSpec spec = std::move(parsed).value();
    static const swarm::core::AreaGrid map = smallMap();
    const bool placedByHand = spec.placement.kind == swarm::config::Placement::Kind::Explicit;
    const bool onThisMap =
        std::all_of(spec.placement.positions.begin(), spec.placement.positions.end(),
                    [](const auto& p) { return !swarm::core::positionFault(0, p, map); }) &&
        (!spec.placement.centre || !swarm::core::positionFault(0, *spec.placement.centre, map));
    if (!onThisMap || (placedByHand && spec.agents > 16)) {
        return 0;  // positions checked against the file's own map, which this is not
    }
    spec.map = map;
    spec.agents = std::min(spec.agents, 16);
    spec.maxTicks = std::min(spec.maxTicks, 8);
    swarm::sim::Simulation sim(spec);
    while (sim.step()) {
    }
    if (sim.fault()) {
        std::abort();
    }
    return 0;
}
