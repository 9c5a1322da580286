#include "swarm/dds/state_intake.hpp"

#include <spdlog/spdlog.h>

#include "swarm/dds/node.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm_msgsPubSubTypes.h"

namespace swarm::dds {

namespace fdds = eprosima::fastdds::dds;

StateReaders stateReadersOn(Node& node, fdds::Subscriber* subscriber, EndpointBatch& made) {
    return {
        made(node.readerOn<msg::RunControlPubSubType>(subscriber, kRunControlTopic, kStateReaderProfile)),
        made(node.readerOn<msg::AreaTilePubSubType>(subscriber, kAreaTileTopic, kStateReaderProfile)),
        made(node.readerOn<msg::AssignmentPubSubType>(subscriber, kAssignmentTopic, kStateReaderProfile))};
}

std::vector<msg::Assignment> StateIntake::take(std::optional<msg::RunControl>& control, AreaAssembler& area,
                                               Roster& roster) {
    takeAll<msg::RunControl>(readers_.control, [&](const msg::RunControl& c, const fdds::SampleInfo& info) {
        if (!fromWorld(info, "run control")) {
            return;
        }
        if ((runId_ && c.run_id() != *runId_) || (control && c.run_id() != control->run_id())) {
            refuse(SampleFault::ForeignState, senderOf(info), "run control of another run");
            return;
        }
        control = c;
    });
    takeAll<msg::AreaTile>(readers_.tiles, [&](const msg::AreaTile& t, const fdds::SampleInfo& info) {
        applyTile(area, t, info);
    });
    std::vector<msg::Assignment> believed;
    takeAll<msg::Assignment>(readers_.assignments,
                             [&](const msg::Assignment& a, const fdds::SampleInfo& info) {
                                 if (fromWorld(info, "an assignment")) {
                                     roster.assign(a.agent_id(), a.participant());
                                     believed.push_back(a);
                                 }
                             });
    return believed;
}

bool StateIntake::fromWorld(const eprosima::fastdds::dds::SampleInfo& info, const char* what) {
    const SenderKey sender = senderOf(info);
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

void StateIntake::applyTile(AreaAssembler& area, const msg::AreaTile& tile,
                            const eprosima::fastdds::dds::SampleInfo& info) {
    if (fromWorld(info, "an area tile") && area.apply(tile) == TileOutcome::Malformed) {
        refuse(SampleFault::BadTile, senderOf(info), "an area tile");
    }
}

void StateIntake::takePheromone(eprosima::fastdds::dds::DataReader* reader, PheromoneAssembler& field) {
    takeAll<msg::PheromoneTile>(
        reader, [&](const msg::PheromoneTile& tile, const eprosima::fastdds::dds::SampleInfo& info) {
            if (fromWorld(info, "a pheromone tile") && field.apply(tile) == TileOutcome::Malformed) {
                refuse(SampleFault::BadTile, senderOf(info), "a pheromone tile");
            }
        });
}

void StateIntake::refuse(SampleFault fault, const SenderKey& sender, const char* what) {
    if (refusals_.count(fault, sender)) {
        spdlog::warn("{}: refused {} from participant {}: {} (counted)", who_, what, hexOf(sender),
                     faultName(fault));
    }
}

}  // namespace swarm::dds
