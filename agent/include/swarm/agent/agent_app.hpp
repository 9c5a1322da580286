#pragma once
/// swarm-agent: one robot as one OS process. It hears its neighbours' beacons over DDS, moves its robot
/// (core::Robot, with the scenario's controller) at the run's tick period, and publishes its own beacon and
/// telemetry.

#include <cstdint>
#include <optional>
#include <string>

#include "swarm/dds/node.hpp"

namespace swarm::agent {

struct AgentOptions {
    dds::NetworkOptions network;
    std::optional<std::uint32_t> id;  ///< none: ask the world for one
    double maxSeconds = 3600;         ///< hard bound on the process's life
    /// Where the robot's body is kept (body.hpp): an agent started again with the same id and path takes
    /// its robot back from there. Empty: kept nowhere.
    std::string bodyPath;
    /// Join again as a new participant when the world's state has not come this long after joining (a
    /// secured run: Fast DDS 2.9.1 sometimes loses a handshake; docs/security.md). Unset: wait.
    std::optional<double> rejoinAfterSeconds;
    /// The participant id to take instead of network.participantId when this robot's last process died with
    /// that one (participantIdAfter, body.hpp).
    std::optional<int> spareParticipantId;
};

class AgentApp {
  public:
    explicit AgentApp(AgentOptions options) : options_(std::move(options)) {}
    /// Runs until the world stops the run, the scenario fails this robot, a stop signal, or maxSeconds.
    /// Returns the exit code: 0 normal end (also when failed by the scenario), 1 error.
    int run();

  private:
    static constexpr int kNotJoined = -1;  // runOnce: no state from the world within rejoinAfterSeconds
    /// One participant's life: join, wait for the state, run; kNotJoined when the state did not come.
    int runOnce(long long deadlineNs, int attempt);

    AgentOptions options_;
};

}  // namespace swarm::agent
