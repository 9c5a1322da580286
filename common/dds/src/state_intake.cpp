#include "swarm/dds/state_intake.hpp"

#include <spdlog/spdlog.h>

namespace swarm::dds {

std::vector<msg::Assignment> StateIntake::take(const HeardState& heard,
                                               std::optional<msg::RunControl>& control, AreaAssembler& area,
                                               Roster& roster) {
    for (const auto& [c, from, receivedNs] : heard.controls) {
        if (!fromWorld(from, "run control")) {
            continue;
        }
        if ((runId_ && c.run_id() != *runId_) || (control && c.run_id() != control->run_id())) {
            refuse(SampleFault::ForeignState, from, "run control of another run");
            continue;
        }
        control = c;
    }
    for (const auto& [tile, from, receivedNs] : heard.tiles) {
        if (fromWorld(from, "an area tile") && area.apply(tile) == TileOutcome::Malformed) {
            refuse(SampleFault::BadTile, from, "an area tile");
        }
    }
    std::vector<msg::Assignment> believed;
    for (const auto& [a, from, receivedNs] : heard.assignments) {
        if (fromWorld(from, "an assignment")) {
            roster.assign(a.agent_id(), a.participant());
            believed.push_back(a);
        }
    }
    return believed;
}

bool StateIntake::fromWorld(const SenderKey& sender, const char* what) {
    const int before = world_.successions();
    if (world_.believe(sender, *presence_)) {
        if (world_.successions() != before) {
            spdlog::info("{}: the run's world left the domain; participant {} speaks for it now", who_,
                         hexOf(sender));
        }
        return true;
    }
    refuse(SampleFault::ForeignState, sender, what);
    return false;
}

void StateIntake::takePheromone(const std::vector<Heard<msg::PheromoneTile>>& heard,
                                PheromoneAssembler& field) {
    for (const auto& [tile, from, receivedNs] : heard) {
        if (fromWorld(from, "a pheromone tile") && field.apply(tile) == TileOutcome::Malformed) {
            refuse(SampleFault::BadTile, from, "a pheromone tile");
        }
    }
}

void StateIntake::refuse(SampleFault fault, const SenderKey& sender, const char* what) {
    if (refusals_.count(fault, sender)) {
        spdlog::warn("{}: refused {} from participant {}: {} (counted)", who_, what, hexOf(sender),
                     faultName(fault));
    }
}

}  // namespace swarm::dds
