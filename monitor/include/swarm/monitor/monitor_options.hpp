#pragma once
/// What swarm-monitor is told on its command line: its network, its run directory, when a robot is lost,
/// its dashboard, whether it continues a record. The monitor's parts (the run summary) read it.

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

}  // namespace swarm::monitor
