#pragma once
/// What an agent says of its robot: the beacon each tick (its neighbours' and the monitor's), the telemetry
/// once a second (the monitor's). Pure.

#include <array>
#include <cstdint>
#include <map>

#include "swarm/agent/beacon_counters.hpp"
#include "swarm/core/controller.hpp"
#include "swarm/dds/sample_check.hpp"
#include "swarm_msgs.h"

namespace swarm::agent {

/// The beacon of `robot` (robot id `self`) after its move of `tick`: numbered `seq`, stamped `stampNs`.
msg::Beacon beaconOf(std::uint32_t self, const core::Robot& robot, long long tick, std::uint64_t seq,
                     long long stampNs);

/// Telemetry goes out every this many ticks (once a second at the paper's 100 ms ticks).
inline constexpr long long kTelemetryEveryTicks = 10;

/// What this robot knows of itself at tick `tick`.
struct RobotReport {
    std::uint32_t self = 0;
    long long tick = 0;
    double distance = 0.0;           ///< moved so far, by this process and its predecessors
    std::size_t neighboursHeld = 0;  ///< neighbours whose beacon the perception holds
    /// Of them, those within range with the newest beacon possible, by the key of their node.
    std::map<std::uint32_t, std::uint32_t> freshInRangeByNode;
};

/// The telemetry of `robot`, with the beacon counters and the samples refused so far, by fault; by_node has
/// an entry for each node it holds a fresh neighbour of or has had a beacon from.
msg::Telemetry telemetryOf(const RobotReport& robot, const BeaconCounters& counters,
                           const std::array<std::uint64_t, dds::kSampleFaultKinds>& refused);

}  // namespace swarm::agent
