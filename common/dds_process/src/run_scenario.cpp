#include "swarm/dds_process/run_scenario.hpp"

#include <vector>

#include "swarm/dds/link_settings.hpp"

namespace swarm::app {

core::Result<config::ScenarioSpec> scenarioOfRun(const msg::RunControl& control) {
    config::Overrides chosen;
    if (!control.controller().empty()) {
        chosen.controller = control.controller();
    }
    auto parsed = config::parseScenario(control.scenario_text(), "run_control:" + control.run_id(), chosen,
                                        config::MapSource::External);
    if (!parsed) {
        return core::Error{"the world's scenario does not parse: " + parsed.error()};
    }
    config::ScenarioSpec spec = std::move(parsed).value();
    spec.agents = static_cast<int>(control.agents());
    spec.seed = control.seed();
    spec.rCovCells = control.r_cov();
    spec.maxTicks = static_cast<int>(control.max_ticks());
    spec.link = dds::fromMessage(control.link());  // the world's, with the command line's overrides
    return spec;
}

}  // namespace swarm::app
