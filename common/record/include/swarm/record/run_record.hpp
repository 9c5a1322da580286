#pragma once
/// What one run leaves behind, whoever ran it (the simulator now, the monitor of a distributed run
/// later): a summary, the final positions and a per-tick time series, written as a run directory.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "swarm/core/area_grid.hpp"
#include "swarm/core/link_model.hpp"
#include "swarm/core/metrics.hpp"
#include "swarm/core/result.hpp"

namespace swarm::record {

struct TickSample {
    int tick = 0;
    core::PlacementMetrics placement;
    double totalDistance = 0.0;  ///< cells moved by all robots so far
    int converged = 0;           ///< robots in the converged state
    int alive = 0;
    int areaVersion = 0;  ///< how many times the area changed so far
};

struct RobotPosition {
    std::uint32_t id = 0;
    core::Vec2 pos = core::Vec2::Zero();
};

/// Every robot at one tick, for pictures and replay (positions.bin).
struct RobotState {
    std::uint32_t id = 0;
    core::Vec2 pos = core::Vec2::Zero();
    bool alive = true;
    bool converged = false;
};
struct Frame {
    int tick = 0;
    std::vector<RobotState> robots;
};

/// The area from `tick` on (areas/vVERSION.pgm).
struct AreaVersion {
    int tick = 0;
    int version = 0;
    core::AreaGrid grid;
};

/// What the agents received once the run had settled (monitor::steadyStateBeaconsPerTick).
struct SteadyStateBeacons {
    unsigned fromTick = 0;
    double beaconsReceivedByAgentsPerTick = 0.0;  ///< in-range beacons, the whole swarm's, per tick
};

/// What the network did during a distributed run, as the monitor and the agents measured it.
/// Delivery from the robots on one node to the robots on another, or on the same (docs/orchestrators.md,
/// "Beacons between nodes").
struct NodePairDelivery {
    std::string from;              ///< the senders' node
    std::string to;                ///< the receivers' node
    std::uint64_t expected = 0;    ///< as inRangeDelivery's, of the senders on `from` and receivers on `to`
    std::uint64_t heard = 0;       ///< of them, held fresh
    double beaconAgeMeanMs = 0.0;  ///< as agentBeaconAgeMeanMs, of the beacons from `from` used on `to`
    double lossRate = 0.0;         ///< as agentLossRate, of the beacons from `from` to `to`
};

/// A robot unheard for a while, as the monitor saw it.
struct Silence {
    std::uint32_t agent = 0;
    double ms = 0.0;
    double endedAtSeconds = 0.0;  ///< as events' t_s: since the first monitor started
};

struct NetworkSummary {
    std::string transport;                      ///< "shm" or "udp"
    std::string discovery;                      ///< "simple" or "server"
    std::string ddsChosenBy;                    ///< "auto" (by the swarm's size) or "flags"
    bool mailboxes = false;                     ///< UDP's user data through the agents' mailboxes
    std::string security = "none";              ///< "dds-security" (swarm run --secure) or "none"
    std::size_t agentProcesses = 0;             ///< the participants that spoke for the robots
    std::uint64_t beaconsReceivedByAgents = 0;  ///< from agent telemetry
    std::uint64_t beaconsLostByAgents = 0;      ///< sequence gaps seen by agents
    double agentLossRate = 0.0;                 ///< lost / (received + lost)
    std::uint64_t beaconsAtMonitor = 0;
    double beaconAgeP50Ms = 0.0;  ///< send stamp to monitor receipt
    double beaconAgeP99Ms = 0.0;
    std::optional<double> allJoinedSeconds;  ///< monitor start to the last expected agent's first beacon
    std::uint32_t loopOverruns = 0;          ///< ticks agents had to skip
    /// The longest a robot the monitor did not call lost went unheard (none: no robot heard twice): the
    /// margin to the monitor's deadline for calling it lost.
    std::optional<Silence> longestSilence;
    std::optional<SteadyStateBeacons> steadyState;  ///< none in a run too short for one
    /// Mean latency of the beacons agents used: send stamp to the tick of use, link model included.
    double agentBeaconAgeMeanMs = 0.0;
    /// Neighbours within d_max whose beacon of this or the last tick an agent held, over all the
    /// neighbours within d_max the monitor saw (sampled with each telemetry message).
    std::optional<double> inRangeDelivery;
    /// Samples refused as not to be believed, per reason (docs/dds.md, "Bad data from the network"): by
    /// the monitor itself, by the agents (from their telemetry), and join requests by the world (from its
    /// run control; counted since the world's last start).
    std::map<std::string, std::uint64_t> rejectedAtMonitor;
    std::map<std::string, std::uint64_t> rejectedByAgents;
    std::map<std::string, std::uint64_t> rejectedAtWorld;
    /// The robots on each node (host) their telemetry named, by node; and delivery between each pair.
    std::map<std::string, std::vector<std::uint32_t>> robotsByNode;
    std::vector<NodePairDelivery> betweenNodes;
};

/// What the kernel did to packets between agent hosts in a `swarm run --netns` (docs/network.md).
struct KernelImpairment {
    double lossProbability = 0.0;  ///< iptables `-m statistic --mode random` drop at the receiving host
    double delayMs = 0.0;          ///< NFQUEUE hold by swarm-netdelay
    double jitterMs = 0.0;         ///< normal, clipped at ±3σ, as in the link model
    bool netemInKernel = false;    ///< whether tc netem was there (the delay uses NFQUEUE either way)

    bool delays() const { return delayMs > 0 || jitterMs > 0; }
};

/// How a network partition showed in the coverage (docs/network.md).
struct PartitionEffect {
    core::Partition partition;
    double coverageAtStart = 0.0;  ///< at the first sample at or after start_tick
    double coverageAtHeal = 0.0;   ///< at the first sample at or after end_tick
    double coverageFinal = 0.0;
    /// The first tick after the heal at which coverage is within 1 point of the final coverage.
    std::optional<int> recoveredTick;
};

/// The effect of each partition that started within the series (empty series: none).
std::vector<PartitionEffect> partitionEffects(const std::vector<TickSample>& series,
                                              const std::vector<core::Partition>& partitions);

/// How whole a distributed run's record is (docs/records.md, "Written as the run goes").
struct RecordContinuity {
    int monitorRestarts = 0;  ///< monitors started after the first, each continuing the record
    int worldRestarts = 0;    ///< worlds that resumed the run after the one before had left
    int ticksMissing = 0;     ///< ticks between the first and the last sample that have none
    /// Robots alive when a monitor restarted that it had not heard again when the run ended: what the
    /// summary says of them (position, coverage) is from before the restart.
    std::vector<std::uint32_t> unheardSinceRestart;
};

/// Ticks between the series' first and last sample that have no sample (the series ascends).
int ticksMissing(const std::vector<TickSample>& series);

struct RunSummary {
    std::string scenario;
    std::string mode;        ///< "sim" for swarm sim
    std::string controller;  ///< what the robots ran (core::controllerName)
    /// Its parameters, defaults filled in, as a JSON object (ScenarioSpec::controllerParameters); empty when
    /// not known (a summary read back).
    std::string controllerParameters;
    std::uint64_t seed = 0;
    int agents = 0;  ///< robots at the start
    int alive = 0;   ///< robots at the end
    double rCovCells = 0.0;
    double tickMs = 0.0;
    int ticks = 0;  ///< ticks run
    /// metrics.csv and positions.bin hold tick 0, every k-th tick after it and the last tick; the final
    /// metrics here are always of the last tick (docs/records.md, "Sampled series").
    int sampleEveryTicks = 1;
    std::optional<int> convergenceTick;
    double totalDistance = 0.0;
    core::PlacementMetrics final;            ///< measured on the final positions
    core::LinkParams link;                   ///< the link model configured for the run
    std::optional<NetworkSummary> network;   ///< distributed runs only
    std::optional<KernelImpairment> kernel;  ///< runs in network namespaces only
    std::vector<PartitionEffect> partitions;
    std::optional<RecordContinuity> continuity;  ///< distributed runs only
};

struct RunRecord {
    RunSummary summary;
    std::vector<RobotPosition> finalPositions;
    std::vector<TickSample> series;   ///< empty when the run did not record one
    std::vector<std::string> events;  ///< events.log lines (distributed runs); none: no file
    std::vector<Frame> frames;        ///< every robot at each sampled tick; none: no positions.bin
    std::vector<AreaVersion> areas;   ///< the area at the start and after each change; none: no areas/
    /// Why a simulated run stopped before its end (sim::Simulation::fault): such a record is not written.
    std::optional<std::string> fault;
};

/// Writes DIR/summary.json, DIR/final_positions.csv (id,x,y) and DIR/metrics.csv (one row per tick),
/// DIR/positions.bin and DIR/areas/ when the record has frames and areas (docs/records.md), and
/// DIR/events.log; creates DIR. Fails with a message naming the file that could not be written.
core::Status writeRunDirectory(const RunRecord& record, const std::string& dir);

/// Reads back a run directory: of the summary its scenario, mode, controller, agents, alive, r_cov, tick_ms,
/// ticks, convergence tick and final coverage, entropy and distance; metrics.csv, positions.bin and areas/.
/// Fails with a message naming the file and the key that is missing or malformed (it never guesses).
core::Result<RunRecord> readRunDirectory(const std::string& dir);

/// A run directory's file by name (`metrics.csv`, `areas/area_0.pgm`), or nullopt when it cannot be read.
using RunFileReader = std::function<std::optional<std::string>(const std::string& name)>;
/// readRunDirectory over files from anywhere (a fuzzer's bytes); `dir` only names them in messages.
core::Result<RunRecord> parseRunFiles(const RunFileReader& read, const std::string& dir);

/// One positions.bin record: little-endian u32 tick, u32 id, f32 x, f32 y, u32 flags (bit 0 alive,
/// bit 1 converged); 20 bytes, no header, ticks ascending.
inline constexpr std::size_t kPositionRecordBytes = 20;

/// The summary as a JSON object (the content of summary.json).
std::string summaryJson(const RunSummary& summary);

/// The number after `"key": ` in summary.json text (its first occurrence); nothing when absent or null.
std::optional<double> summaryNumber(const std::string& summaryJson, const std::string& key);

/// The header of metrics.csv, and one row of it.
std::string metricsCsvHeader();
std::string metricsCsvRow(const TickSample& sample);

}  // namespace swarm::record
