#include "swarm/dds/state_intake.hpp"

#include <spdlog/spdlog.h>

#include "swarm/dds/node.hpp"

namespace swarm::dds {

bool StateIntake::fromWorld(const eprosima::fastdds::dds::SampleInfo& info, const char* what) {
    const SenderKey sender = senderOf(info);
    if (world_.believe(sender)) {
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

void StateIntake::refuse(SampleFault fault, const SenderKey& sender, const char* what) {
    if (refusals_.count(fault, sender)) {
        spdlog::warn("{}: refused {} from participant {}: {} (counted)", who_, what, hexOf(sender),
                     faultName(fault));
    }
}

}  // namespace swarm::dds
