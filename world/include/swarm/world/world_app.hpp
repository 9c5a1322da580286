#pragma once
/// swarm-world: owns the run. It publishes the scenario and the run clock (RunControl) and the area
/// map as tiles (both transient-local, so late joiners get the current state), gives ids to agents
/// that ask, starts the clock when the swarm has joined, runs the dynamic-area and failure schedule on
/// that clock and republishes only the tiles that changed. With joinSettleSeconds the swarm's size is
/// not known in advance: the run control is first published at the start, with the count that joined.

#include <optional>
#include <string>

#include "swarm/config/scenario.hpp"
#include "swarm/dds/node.hpp"

namespace swarm::world {

struct WorldOptions {
    dds::NetworkOptions network;
    std::string scenarioPath;
    config::Overrides overrides;
    /// Give up (exit 1, run STOPPED) when not every agent has joined after this long; default
    /// app::defaultJoinTimeoutSeconds(agents).
    std::optional<double> joinTimeoutSeconds;
    /// When set, the run has as many agents as join: it starts once at least one has joined and none
    /// has for this long (for `docker-compose up --scale agent=N`, where nobody tells the world N).
    std::optional<double> joinSettleSeconds;
    /// Between the last join and tick 0; default 1 s + 50 ms per agent: agents beacon meanwhile, and
    /// discovery takes longer to settle the more participants there are (docs/dds.md).
    std::optional<double> startDelaySeconds;
    /// Tick 0 also waits until the monitor hears every robot (each agent says whether the monitor matches
    /// its telemetry and beacons): a run the monitor cannot see from its start is not started. Not with
    /// joinSettleSeconds, whose agents learn their starts only at the start.
    bool awaitMonitor = false;
    double maxSeconds = 3600;  ///< hard bound on the process's life
    /// Where the world keeps what it needs to resume its run after a crash (world_state.hpp); a world
    /// started again with the same arguments finds it there and resumes. Empty: kept nowhere.
    std::string statePath;
};

class WorldApp {
  public:
    explicit WorldApp(WorldOptions options) : options_(std::move(options)) {}
    /// 0 after a normal end, 1 on a DDS failure or when the swarm did not assemble in time, 2 on a bad
    /// scenario (nothing started).
    int run();

  private:
    WorldOptions options_;
};

}  // namespace swarm::world
