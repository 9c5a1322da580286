#pragma once
/// A sample as a session hears it through its ports: the message, who sent it and when it arrived. The
/// ports' DDS side fills it from a reader (takeHeard, node.hpp); a unit test, from its own script.

#include <optional>
#include <vector>

#include "swarm/dds/sample_check.hpp"
#include "swarm_msgs.h"

namespace swarm::dds {

template <typename Message>
struct Heard {
    Message message;
    SenderKey from{};          ///< the participant whose writer sent it
    long long receivedNs = 0;  ///< when it reached this participant (CLOCK_REALTIME)
};

/// The world's three state topics as they came since the last take, oldest first.
struct HeardState {
    std::vector<Heard<msg::RunControl>> controls;
    std::vector<Heard<msg::AreaTile>> tiles;
    std::vector<Heard<msg::Assignment>> assignments;
};

}  // namespace swarm::dds
