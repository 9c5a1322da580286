#pragma once
/// What swarm-world is told on its command line: its network, the scenario, how its run assembles and
/// where it keeps what it needs to resume.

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

}  // namespace swarm::world
