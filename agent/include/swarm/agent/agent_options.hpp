#pragma once
/// What swarm-agent is told on its command line (agent/main.cpp), for its session (agent_session.hpp).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "swarm/dds/node.hpp"  // NetworkOptions

namespace swarm::agent {

struct AgentOptions {
    dds::NetworkOptions network;
    std::vector<std::uint32_t> ids;  ///< the robots it runs; empty: ask the world for `robots` of them
    int robots = 1;                  ///< how many robots, when the world gives the ids
    /// The node (host) the process runs on, as beacons and telemetry carry it (dds::isNodeName).
    std::string node;
    double maxSeconds = 3600;  ///< hard bound on the process's life
    /// Where each robot's body is kept (bodyPathOf): an agent started again with the same ids and folder
    /// takes its robots back from there. Empty: kept nowhere.
    std::string bodyDir;
    /// Join again as a new participant when the world's state has not come this long after joining (a
    /// secured run: Fast DDS 2.9.1 sometimes loses a handshake; docs/security.md). Unset: wait.
    std::optional<double> rejoinAfterSeconds;
    /// The participant id to take instead of network.participantId when the last process of these robots
    /// died with that one (participantIdAfter, body.hpp).
    std::optional<int> spareParticipantId;
};

/// Where robot `id`'s body is kept in `bodyDir`.
std::string bodyPathOf(const std::string& bodyDir, std::uint32_t id);

}  // namespace swarm::agent
