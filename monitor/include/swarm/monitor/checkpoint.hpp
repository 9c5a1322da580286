#pragma once
/// What a monitor knows about a run beyond its record, kept beside the record (monitor.state) so that a
/// monitor started after one that died continues the run's figures instead of starting them again
/// (docs/dds.md, "When a process dies"). Pure file I/O: no DDS.

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "swarm/core/result.hpp"
#include "swarm/dds/sample_check.hpp"
#include "swarm/monitor/node_links.hpp"

namespace swarm::monitor {

struct Checkpoint {
    std::string runId;
    long long bootNs = 0;   ///< the first monitor's start: events' t_s and all_joined_seconds count from it
    int restarts = 0;       ///< monitors started after the first
    int worldRestarts = 0;  ///< worlds that took over from one that left the domain, as monitors saw it
    std::optional<double> allJoinedSeconds;
    std::optional<int> convergenceTick;
    std::uint64_t beaconsAtMonitor = 0;
    std::uint64_t inRangeExpected = 0;
    std::uint64_t inRangeHeard = 0;
    std::array<std::uint64_t, dds::kSampleFaultKinds> refusedAtMonitor{};
    std::map<NodeLinks::Pair, NodeLinks::Count> betweenNodes;  ///< NodeLinks::total()
};

/// DIR/monitor.state.
std::string checkpointPath(const std::string& dir);
/// DIR/monitor.control: the last run control the monitor took (dds::saveSamples), for a monitor started
/// again once the world has gone.
std::string savedControlPath(const std::string& dir);
/// DIR/monitor.telemetry: every agent's last telemetry, likewise.
std::string savedTelemetryPath(const std::string& dir);
/// Replaces the file at `path` in one step (write beside it, then rename): a kill leaves the old or the new.
core::Status saveCheckpoint(const Checkpoint& checkpoint, const std::string& path);
/// The checkpoint at `path`; nullopt when there is none; an error naming the line that is malformed.
core::Result<std::optional<Checkpoint>> loadCheckpoint(const std::string& path);

}  // namespace swarm::monitor
