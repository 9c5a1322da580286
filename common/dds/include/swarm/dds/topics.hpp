#pragma once
/// Every DDS topic name, QoS profile name and partition name of swarm-dvf, in one place.
/// The QoS behind the profile names is in common/dds/swarm_qos.xml (docs/dds.md).

#include <string>
#include <vector>

namespace swarm::dds {

inline constexpr const char* kBeaconTopic = "swarm/beacon";
inline constexpr const char* kAreaTileTopic = "swarm/area_tile";
inline constexpr const char* kRunControlTopic = "swarm/run_control";
inline constexpr const char* kTelemetryTopic = "swarm/telemetry";
inline constexpr const char* kJoinRequestTopic = "swarm/join_request";
inline constexpr const char* kAssignmentTopic = "swarm/assignment";

inline constexpr const char* kBeaconWriterProfile = "swarm.beacon.writer";
inline constexpr const char* kBeaconReaderProfile = "swarm.beacon.reader";
inline constexpr const char* kStateWriterProfile = "swarm.state.writer";
inline constexpr const char* kStateReaderProfile = "swarm.state.reader";
inline constexpr const char* kEventWriterProfile = "swarm.event.writer";
inline constexpr const char* kEventReaderProfile = "swarm.event.reader";

/// Beacons travel in one partition per square cell of the map (side = the perception range), so that
/// an agent only matches the writers of the cells it can perceive into (docs/dds.md).
std::string cellPartition(int cellX, int cellY);
/// The partitions an agent at cell (cellX, cellY) listens to: its cell and the eight around it.
std::vector<std::string> neighbourhoodPartitions(int cellX, int cellY);
/// A partition pattern that matches every cell: the monitor hears all beacons.
inline constexpr const char* kAllCellsPartition = "cell*";

}  // namespace swarm::dds
