#pragma once
/// One robot of an agent process (docs/design-shared-processes.md): its join, its body, its controller, its
/// perception, its counters and its beacons' sequence. The process holds one or more of them behind one
/// participant, gives each the beacons its readers took and writes their beacons; everything a robot decides
/// is its own.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "swarm/agent/beacon_counters.hpp"
#include "swarm/agent/beacon_intake.hpp"
#include "swarm/agent/body.hpp"
#include "swarm/agent/join_step.hpp"
#include "swarm/agent/start_hearing.hpp"
#include "swarm/config/scenario.hpp"
#include "swarm/core/boundary.hpp"
#include "swarm/core/perception.hpp"
#include "swarm/dds/area_tiles.hpp"
#include "swarm/dds/node.hpp"
#include "swarm/dds/sample_check.hpp"

namespace swarm::agent {

/// What a robot stands on while it decides: the run's scenario (its map as the world last published it) and
/// that map's boundary field.
struct RobotWorld {
    const config::ScenarioSpec& spec;
    const core::BoundaryField& boundary;
};

class HostedRobot {
  public:
    /// `token`: unique to this robot of this process; `id`: the robot asked for (none: any).
    HostedRobot(std::string token, std::optional<std::uint32_t> id, long long sinceNs,
                std::optional<RejoinPatience> patience)
        : joining_(std::move(token), id, sinceNs, patience) {}
    HostedRobot(const HostedRobot&) = delete;  // the intake holds references into it
    HostedRobot& operator=(const HostedRobot&) = delete;

    JoinStep& joining() { return joining_; }
    const JoinStep& joining() const { return joining_; }

    /// Builds the robot the world gave us: where `body` left it, else at its start. `bodyFile`: where it is
    /// kept from now on (none: nowhere).
    void take(const config::ScenarioSpec& spec, const std::optional<BodyState>& body,
              std::optional<BodyFile> bodyFile, dds::Roster& roster, long long nowNs);

    std::uint32_t id() const { return *joining_.id(); }
    const core::Vec2& position() const { return robot_->position(); }
    std::uint32_t startNeighbours() const { return hearing_->neighbours(); }
    std::uint32_t startNeighboursHeard() const { return hearing_->neighboursHeard(); }
    const StartHearing& hearing() const { return *hearing_; }
    long long listeningSinceNs() const { return listeningSinceNs_; }
    /// The scenario has failed this robot: it is silent until the run ends.
    bool failed() const { return failed_; }
    void fail() { failed_ = true; }

    /// Before tick 0: the beacons taken, each screened and, if believed, heard for the assembly; true when
    /// one more start neighbour is heard than last asked (the world is to be told).
    bool hearBeforeStart(std::span<const KeptBeacon> taken);
    /// At tick 0: the newest beacon of each robot heard before it, for the first decision.
    void takeKept(long long tick);
    /// The beacons taken at `tick` go through the intake to the perception, which holds them for their
    /// latency; what it delivers is counted.
    void hear(std::span<const KeptBeacon> taken, long long tick, long long nowNs);
    /// Decides and moves (through the actuator's delay). `areaChanges`: the cells the map changed since the
    /// last tick; one within d_max (core::changedWithin, or a partition that heals) releases a converged
    /// robot. `field`: BAPS's shared
    /// field, else null. Fails (the process stops) when the move left the map.
    core::Status decideAndMove(long long tick, const RobotWorld& world,
                               std::span<const core::Cell> areaChanges, const core::PheromoneField* field);
    /// Its beacon of `tick` (0: while the swarm assembles), for the process to write.
    msg::Beacon beacon(long long tick, long long nowNs);
    /// Its body record; fails with the message of a file error.
    core::Status keep(long long tick, const std::string& runId, int participantId);
    /// Its telemetry of `tick`, every kTelemetryEveryTicks, with `processRefusals` (samples the process
    /// refused, not beacons) added to its own; nullopt on the other ticks.
    std::optional<msg::Telemetry> telemetry(long long tick, const dds::Refusals* processRefusals);
    /// The run has ended: nothing to take back.
    void release();

    BeaconCounters& counters() { return counters_; }
    /// Of its neighbours, those the last hear() forgot while surely still in reach
    /// (core::Perception::silencedInReach), and the beacons it delivered.
    const std::vector<std::uint32_t>& silencedInReach() const { return perception_->silencedInReach(); }
    const std::vector<core::Beacon>& delivered() const { return delivered_; }

  private:
    double distance() const { return distanceBefore_ + robot_->distanceMoved(); }

    JoinStep joining_;
    std::optional<BodyFile> bodyFile_;
    std::optional<core::Robot> robot_;
    double distanceBefore_ = 0.0;  ///< moved by this robot's earlier processes
    std::uint64_t seq_ = 0;
    std::optional<core::Rng> rng_;
    BeaconCounters counters_;
    dds::Refusals refusals_;  ///< beacons refused, reported in its telemetry
    std::optional<core::Perception> perception_;
    std::optional<BeaconIntake> intake_;
    std::optional<StartHearing> hearing_;
    long long listeningSinceNs_ = 0;   ///< when it began to beacon and listen
    std::int64_t reportedHeard_ = -1;  ///< start neighbours heard as last told to the world
    std::vector<core::Perceived> perceived_;
    std::vector<core::Beacon> delivered_;
    long long lastTelemetryTick_ = 0;
    bool failed_ = false;
};

}  // namespace swarm::agent
