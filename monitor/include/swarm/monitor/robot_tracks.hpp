#pragma once
/// What the monitor knows of each robot from the beacons it believed: where it is, whether it is alive,
/// how far it went. Pure: no DDS calls, no clock (times come in); the caller turns what changed into
/// events.

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "swarm/core/area_grid.hpp"
#include "swarm/core/link_model.hpp"
#include "swarm/record/run_record.hpp"

namespace swarm::monitor {

struct Track {
    core::Vec2 pos = core::Vec2::Zero();  // the newest beacon's, or the record's last frame's after a restart
    bool converged = false;
    bool alive = true;
    std::uint64_t seq = 0;
    long long stampNs = 0;  // the newest beacon's send stamp
    long long lastHeardNs = 0;
    double distance = 0.0;         // integrated from beacons
    bool heardSinceResume = true;  // false from a monitor's restart until the robot's first beacon after it
};

/// One believed beacon, as the tracks take it.
struct HeardBeacon {
    std::uint32_t id = 0;
    core::Vec2 pos = core::Vec2::Zero();
    core::Vec2 lastMove = core::Vec2::Zero();
    bool converged = false;
    std::uint64_t seq = 0;
    long long stampNs = 0;
};

/// A robot lost to silence: `sinceRestart` when a restarted monitor never heard it within the rediscovery
/// allowance, rather than one that fell silent.
struct Silenced {
    std::uint32_t id = 0;
    bool sinceRestart = false;
};

/// The longest a robot went unheard between two of its beacons while it was not lost: how near the run
/// came to calling a live robot lost (MonitorOptions::lostAfterMs).
struct LongestSilence {
    std::uint32_t id = 0;
    long long ns = 0;
    long long endedAtNs = 0;  ///< when the beacon that ended it was taken
};

/// How long a restarted monitor waits to hear again a robot that was alive in its record before it gives
/// it up: 10 s plus 0.1 s per robot (a new participant discovered 100 agents in 6 to 8 s on 2 cores).
constexpr long long rediscoveryAllowanceNs(int agents) {
    return 10'000'000'000LL + 100'000'000LL * agents;
}

/// The alive robots' state at one sample, and the distance every robot has gone.
struct SwarmSnapshot {
    std::vector<core::Vec2> positions;  ///< of the alive robots
    int converged = 0;                  ///< of the alive robots
    double totalDistance = 0.0;
    record::Frame frame;  ///< every robot heard, alive or not
};

class RobotTracks {
  public:
    enum class News {
        Duplicate,   ///< a beacon it had, from the other cell of the robot's handover (docs/dds.md)
        Joined,      ///< the robot's first beacon
        Moved,       ///< a beacon of a robot it knew alive
        Rejoined,    ///< the first beacon of a robot it had reported lost
        FromFailed,  ///< a beacon of a robot the scenario failed, sent before it learned so: ignored
    };

    /// A restarted monitor starts from the robots of its record's last frame at `nowNs`. One alive there is
    /// not accounted for until it has been heard again (a new participant discovers a swarm in seconds, not
    /// in the 1 s after which a robot heard before counts as lost), or silent() gives it up. Its first beacon
    /// after the gap adds the straight chord from there to its distance.
    void resumeFrom(const record::Frame& frame, long long nowNs);

    /// A monitor that made its participant again (RediscoveryRule) at `nowNs` treats every alive robot as a
    /// restarted one does: not accounted for until heard again or given up after the rediscovery allowance.
    void listenAgain(long long nowNs);

    /// Takes a beacon heard at `nowNs`. The distance adds the beacon's own last move, or over a sequence
    /// gap the straight chord from the last position heard (the best guess).
    News hear(const HeardBeacon& beacon, long long nowNs);

    /// Marks these robots lost for good (the scenario failed them: none comes back, so a beacon still in
    /// flight is not a rejoin); returns those newly failed that were not lost already, heard or not.
    std::vector<std::uint32_t> fail(const std::vector<std::uint32_t>& ids);
    /// Robots not heard for `silenceNs`, and those alive at a restart and not heard for `rediscoveryNs`
    /// since, lost now.
    std::vector<Silenced> silent(long long nowNs, long long silenceNs, long long rediscoveryNs);

    /// The other alive robots within `rangeCells` of robot `id` (none when unknown), heard at or after
    /// `heardSinceNs`, that none of the scenario's `partitions` cuts off from it at `tick`, in id order: the
    /// neighbours it should hear. A partition is part of the scenario, as the link model is: delivery is
    /// measured against what the model lets through, and a partition is never reported as loss between
    /// nodes. A robot the monitor has not heard lately is not expected either: a killed one stays alive
    /// here until its silence is long enough to call it lost, and its neighbours no longer hear it from
    /// the moment it died.
    std::vector<std::uint32_t> inRangeOf(std::uint32_t id, double rangeCells,
                                         const std::vector<core::Partition>& partitions, int tick,
                                         long long heardSinceNs) const;

    /// The state sampled at `tick`; `distanceBefore` is the record's distance when this monitor took over.
    SwarmSnapshot snapshot(int tick, double distanceBefore) const;

    /// Robots heard (since the restart, for a restarted monitor), lost, or failed by the scenario before they
    /// were heard: every robot there is to wait for.
    std::size_t accountedFor() const;
    /// Whether a robot alive at this monitor's restart has been neither heard again nor given up yet: until
    /// then the swarm's convergence cannot be judged either way.
    bool rehearing() const;
    /// The robots rehearing() waits for, in id order.
    std::vector<std::uint32_t> unheardSinceResume() const;
    /// Where each alive robot is, for final_positions.csv.
    std::vector<record::RobotPosition> alivePositions() const;
    /// Over the beacons taken since this monitor started (a gap across its own restart is not the robot's).
    std::optional<LongestSilence> longestSilence() const { return longestSilence_; }

  private:
    void noteSilence(std::uint32_t id, long long ns, long long endedAtNs);

    std::map<std::uint32_t, Track> tracks_;
    std::set<std::uint32_t> failed_;
    std::optional<LongestSilence> longestSilence_;
};

}  // namespace swarm::monitor
