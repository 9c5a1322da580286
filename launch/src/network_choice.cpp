#include "swarm/launch/network_choice.hpp"

namespace swarm::launch {

std::string NetworkChoice::describe() const {
    std::string text = transport == dds::Transport::Udp ? "udp" : "shared memory";
    text += mailboxes ? " with mailboxes" : "";
    text += discoveryServer ? ", discovery server" : ", simple discovery";
    if (automatic) {
        text += discoveryServer ? " (auto: " + std::to_string(kDiscoveryServerFromAgents) + "+ agents)"
                                : " (auto: under " + std::to_string(kDiscoveryServerFromAgents) + " agents)";
    }
    return text;
}

NetworkChoice chooseNetwork(int agents, std::optional<dds::Transport> transport, bool discoveryServer,
                            bool netns, bool mailboxes) {
    if (netns) {
        return {dds::Transport::Udp, discoveryServer, false, false};
    }
    if (transport || discoveryServer) {
        return {discoveryServer || mailboxes ? dds::Transport::Udp : *transport, discoveryServer, false,
                mailboxes};
    }
    // A large swarm on one host: UDP for discovery, mailboxes for the agents' user data (docs/dds.md).
    const bool large = agents >= kDiscoveryServerFromAgents;
    return {large || mailboxes ? dds::Transport::Udp : dds::Transport::Shm, large, true, large || mailboxes};
}

}  // namespace swarm::launch
