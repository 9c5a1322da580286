#pragma once
/// swarm-agent: one robot as one OS process, or several robots sharing one (docs/design-shared-processes.md).
/// It hears its neighbours' beacons over DDS, moves its robots (core::Robot, with the scenario's controller)
/// at the run's tick period, and publishes each robot's beacon and telemetry.

#include <utility>

#include "swarm/agent/agent_options.hpp"

namespace swarm::agent {

class AgentApp {
  public:
    explicit AgentApp(AgentOptions options) : options_(std::move(options)) {}
    /// Runs until the world stops the run, the scenario fails every robot of it, a stop signal, or
    /// maxSeconds. Returns the exit code: 0 normal end (also when failed by the scenario), 1 error.
    int run();

  private:
    AgentOptions options_;
};

}  // namespace swarm::agent
