#pragma once
/// Every DDS topic name and QoS profile name of swarm-dvf, in one place.
/// The QoS behind the profile names is in common/dds/swarm_qos.xml (docs/dds.md).

#include <string>
#include <utility>
#include <vector>

namespace swarm::dds {

inline constexpr const char* kAreaTileTopic = "swarm/area_tile";
inline constexpr const char* kRunControlTopic = "swarm/run_control";
inline constexpr const char* kTelemetryTopic = "swarm/telemetry";
inline constexpr const char* kJoinRequestTopic = "swarm/join_request";
inline constexpr const char* kAssignmentTopic = "swarm/assignment";
inline constexpr const char* kPheromoneDepositTopic = "swarm/pheromone_deposit";  ///< BAPS runs only
inline constexpr const char* kPheromoneTileTopic = "swarm/pheromone_tile";        ///< BAPS runs only
/// Every robot's beacon, also written here by its process: the monitor (and any tool that watches the whole
/// swarm) reads one topic with one reader, not one per cell. Beside the cell topics, never instead.
inline constexpr const char* kAllBeaconsTopic = "swarm/beacon/all";

inline constexpr const char* kBeaconWriterProfile = "swarm.beacon.writer";
inline constexpr const char* kBeaconReaderProfile =
    "swarm.beacon.reader";  ///< agents' (cells) and the monitor's (all)
inline constexpr const char* kStateWriterProfile = "swarm.state.writer";
inline constexpr const char* kStateReaderProfile = "swarm.state.reader";
inline constexpr const char* kEventWriterProfile = "swarm.event.writer";
inline constexpr const char* kEventReaderProfile = "swarm.event.reader";
/// The participant profile `swarm run` gives /usr/bin/fast-discovery-server (`-x PROFILE@FILE`).
inline constexpr const char* kDiscoveryServerProfile = "swarm.discovery_server";

/// Beacons travel on one topic per square cell of the map (side = the perception range): an agent writes
/// on its cell's topic and reads the topics of its cell and the eight around it, so it matches, and
/// with a Discovery Server even discovers, only agents that can be within its range (docs/dds.md).
/// Named `swarm/beacon/cell_X_Y`, a negative coordinate written with `m` (cell -1, 3: `cell_m1_3`),
/// so that the name is portable (below).
std::string beaconTopic(int cellX, int cellY);
/// The beacon topics an agent in cell (cellX, cellY) reads: its cell and the eight around it.
std::vector<std::string> neighbourhoodBeaconTopics(int cellX, int cellY);
/// The cell a position (cells) falls in, for cells of side `cellSize`.
std::pair<int, int> beaconCell(double x, double y, double cellSize);

/// Whether other DDS implementations accept `name` as a topic name: `[A-Za-z_/][A-Za-z0-9_/]*`, the DDS
/// grammar as Cyclone DDS 0.10 (and so rmw_cyclonedds) enforces it, with the '/' that ROS 2 relies on.
/// Fast DDS accepts anything; a '.' or '-' would still lock out every Cyclone DDS reader.
bool isPortableTopicName(const std::string& name);

}  // namespace swarm::dds
