#pragma once
/// The DDS side of hearing the world's state: the readers of its three topics, and what they hold as
/// HeardState for StateIntake.

#include <fastdds/dds/subscriber/DataReader.hpp>

#include "swarm/dds/heard.hpp"

namespace swarm::dds {

class EndpointBatch;
class Node;

/// The readers of the world's three state topics: run control, area tiles, assignments.
struct StateReaders {
    eprosima::fastdds::dds::DataReader* control = nullptr;
    eprosima::fastdds::dds::DataReader* tiles = nullptr;
    eprosima::fastdds::dds::DataReader* assignments = nullptr;
};
/// The three on `subscriber` with the state reader profile, each made through `made` (a failure is its
/// status, and that reader nullptr).
StateReaders stateReadersOn(Node& node, eprosima::fastdds::dds::Subscriber* subscriber, EndpointBatch& made);

/// Every sample the three readers hold, taken.
HeardState takeState(const StateReaders& readers);

}  // namespace swarm::dds
