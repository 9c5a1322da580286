#pragma once
/// swarm-monitor: hears every beacon, the area and the agents' telemetry; computes the core's metrics
/// once per run tick; notices agents that join, die (beacon deadline missed, or silent) and come back;
/// ends the run at convergence or at the tick limit; writes the run directory.

#include <optional>
#include <string>

#include "swarm/dds/node.hpp"
#include "swarm/record/run_record.hpp"

namespace swarm::monitor {

struct MonitorOptions {
    dds::NetworkOptions network;
    std::string outDir = "run";
    std::string ddsChosenBy =
        "flags";                ///< recorded in summary.json: "auto" when swarm run chose the transport
    double lostAfterMs = 1000;  ///< an agent silent for this long is reported lost
    bool progress = true;       ///< a progress line every second on stdout
    double maxSeconds = 3600;   ///< hard bound on the process's life
    /// What `swarm run --netns` set in the kernel, for the record (the monitor's own links are clean).
    std::optional<record::KernelImpairment> kernel;
    std::optional<int> webPort;            ///< serve the live dashboard on this port
    std::string webAddress = "127.0.0.1";  ///< and this address
    /// Continue the record in outDir of a monitor of the same run that died (its checkpoint and files),
    /// instead of starting a new one; `swarm run` restarts a dead monitor so (docs/dds.md).
    bool resume = false;
};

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
