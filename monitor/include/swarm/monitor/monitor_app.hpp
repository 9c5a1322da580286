#pragma once
/// swarm-monitor: hears every beacon, the area and the agents' telemetry; computes the core's metrics
/// once per run tick; notices agents that join, die (beacon deadline missed, or silent) and come back;
/// ends the run at convergence or at the tick limit; writes the run directory.

#include <utility>

#include "swarm/monitor/monitor_options.hpp"

namespace swarm::monitor {

class MonitorApp {
  public:
    explicit MonitorApp(MonitorOptions options) : options_(std::move(options)) {}
    /// 0 when the run ended (converged or tick limit) and the run directory was written; 1 on a DDS or
    /// write failure; 2 when asked to resume a record of another run or one that cannot be read; 3 when
    /// stopped before the run started (no summary written).
    int run();

  private:
    MonitorOptions options_;
};

}  // namespace swarm::monitor
