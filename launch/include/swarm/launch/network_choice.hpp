#pragma once
/// Which transport and discovery `swarm run` uses: what the user asked for, or else what holds for the
/// swarm's size on one host (measured in docs/dds.md, Scale). Pure: it starts nothing.

#include <optional>
#include <string>

#include "swarm/dds/node.hpp"

namespace swarm::launch {

/// From this many agents `swarm run` picks UDP with a Discovery Server: simple discovery's
/// every-participant-to-every-participant traffic made 100 agents on shared memory lose beacons and
/// overrun ticks, where UDP with a Discovery Server held (docs/dds.md, Scale).
inline constexpr int kDiscoveryServerFromAgents = 50;

struct NetworkChoice {
    dds::Transport transport = dds::Transport::Shm;
    bool discoveryServer = false;
    bool automatic = false;  ///< chosen by the swarm's size, not by flags
    bool mailboxes = false;  ///< UDP's user data to the agents through their mailboxes (docs/dds.md)
    /// One line for the user: what was chosen and why ("udp, discovery server (auto: 50+ agents)").
    std::string describe() const;
};

/// `transport`, `discoveryServer` and `mailboxes` are the user's flags (unset: not given). Without them a
/// small swarm runs on shared memory with simple discovery, a large one (kDiscoveryServerFromAgents) on UDP
/// with a Discovery Server and the agents' mailboxes. --netns always runs UDP with simple discovery over its
/// bridge and never mailboxes; --discovery-server alone implies UDP, and so does --mailboxes, which leaves
/// the choice of discovery to the swarm's size.
NetworkChoice chooseNetwork(int agents, std::optional<dds::Transport> transport, bool discoveryServer,
                            bool netns, bool mailboxes = false);

}  // namespace swarm::launch
