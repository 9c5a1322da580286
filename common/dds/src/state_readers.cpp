#include "swarm/dds/state_readers.hpp"

#include "swarm/dds/node.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm_msgsPubSubTypes.h"

namespace swarm::dds {

StateReaders stateReadersOn(Node& node, eprosima::fastdds::dds::Subscriber* subscriber, EndpointBatch& made) {
    return {
        made(node.readerOn<msg::RunControlPubSubType>(subscriber, kRunControlTopic, kStateReaderProfile)),
        made(node.readerOn<msg::AreaTilePubSubType>(subscriber, kAreaTileTopic, kStateReaderProfile)),
        made(node.readerOn<msg::AssignmentPubSubType>(subscriber, kAssignmentTopic, kStateReaderProfile))};
}

HeardState takeState(const StateReaders& readers) {
    return {takeHeard<msg::RunControl>(readers.control), takeHeard<msg::AreaTile>(readers.tiles),
            takeHeard<msg::Assignment>(readers.assignments)};
}

}  // namespace swarm::dds
