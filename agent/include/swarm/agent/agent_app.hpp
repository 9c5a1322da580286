#pragma once
/// swarm-agent: one robot as one OS process, or several robots sharing one (docs/design-shared-processes.md).
/// It hears its neighbours' beacons over DDS, moves its robots (core::Robot, with the scenario's controller)
/// at the run's tick period, and publishes each robot's beacon and telemetry.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "swarm/dds/node.hpp"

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

class AgentApp {
  public:
    explicit AgentApp(AgentOptions options) : options_(std::move(options)) {}
    /// Runs until the world stops the run, the scenario fails every robot of it, a stop signal, or
    /// maxSeconds. Returns the exit code: 0 normal end (also when failed by the scenario), 1 error.
    int run();

  private:
    static constexpr int kNotJoined = -1;  // runOnce: no state from the world within rejoinAfterSeconds
    /// One participant's life: join, wait for the state, run; kNotJoined when the state did not come.
    int runOnce(long long deadlineNs, int attempt);

    AgentOptions options_;
};

}  // namespace swarm::agent
