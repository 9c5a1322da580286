#pragma once
/// The agent's "join" part: what it asks the world, and what it waits for before its robot can run. Pure:
/// the world's answers come in as the samples the state intake believed.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "swarm_msgs.h"

namespace swarm::agent {

/// How long a secured agent waits for what its handshakes bring (the world's state, the monitor's match, a
/// start neighbour's beacons) before it joins again as a new participant (--rejoin-after, docs/security.md).
/// Each secured participant authenticates with every other, so the wait grows with the handshakes in front
/// of it: the run's robots once their number is known, before that the participants it has discovered (at
/// 50 secured agents those that started last had not had the world's state after 8 s); and it doubles with
/// each attempt, because every new participant costs every other
/// one handshake more: at 50 secured agents a fixed 8 s made them join again 351 to 457 times a run.
struct RejoinPatience {
    static constexpr double kSecondsPerAgent = 0.25;
    double baseSeconds = 0.0;  ///< --rejoin-after
    int attempt = 1;           ///< 1 for the process's first participant

    /// For `peers` participants to authenticate with.
    long long ns(std::size_t peers) const;
};

/// Whether the monitor hears a secured participant's robots, from what it matched: the monitor is the only
/// reader of the telemetry and of `swarm/beacon/all`. From the moment the process has its robots, the
/// monitor must have matched both writers within the patience. If it matched one of them, the participants'
/// handshake held and only the other endpoint's match was lost: make that writer again and wait as long once
/// more, keeping the participant that the monitor and the neighbours hear. Joining again instead silenced
/// the robots at the monitor for the seconds a new participant takes to authenticate, and a run that
/// converged in that gap ended with a robot counted lost (CI, 2026-12-23: 11 of 12 alive, exit 0). If the
/// monitor matched neither, it has never heard this participant: join again.
class MonitorWatch {
  public:
    enum class Verdict {
        Wait,                ///< not both matched yet, still within the patience
        Heard,               ///< both have been matched (once is enough: the monitor may leave at the end)
        MakeTelemetryAgain,  ///< the monitor matches the beacons but not the telemetry: a new writer
        MakeBeaconsAgain,    ///< the monitor matches the telemetry but not the beacons: a new writer
        JoinAgain,           ///< the monitor matches nothing of ours: a new participant
    };
    MonitorWatch(long long sinceNs, long long patienceNs)
        : giveUpNs_(sinceNs + patienceNs), patienceNs_(patienceNs) {}
    /// At `nowNs`, with whether the monitor matches our telemetry writer and our every-beacon writer now.
    Verdict observe(long long nowNs, bool telemetryMatched, bool beaconsMatched);

  private:
    long long giveUpNs_;
    long long patienceNs_;
    bool telemetryHeard_ = false;
    bool beaconsHeard_ = false;
};

/// An agent on discovery servers moving its robots to a new participant (dds::RediscoveryRule: neighbours
/// silenced while surely in reach and not heard again), made beside the old one, which beacons on meanwhile
/// (docs/orchestrators.md, "A cut between nodes"). The old one is deleted once the new one hears the world
/// (its run control came through the new one's own reader); one that does not within kHearWorldWaitNs is
/// given up, and the old one kept: a world across a cut would not grant the robots until the heal, and they
/// would be silent all that time. The new one asks for the robots once its discovery no
/// longer sees the old one, or kLeaveWaitNs has passed: the world grants a robot only when its holder has
/// left the domain, and counts a join for a held robot as an impersonation. From the old one's deletion
/// until the world's assignments give the new one every robot its robots are silent: every receiver would
/// refuse their beacons and telemetry as an impersonation. Pure: the process observes, acts on the step.
class ParticipantMove {
  public:
    static constexpr long long kHearWorldWaitNs = 3'000'000'000;
    static constexpr long long kLeaveWaitNs = 1'000'000'000;

    enum class Step {
        Wait,      ///< nothing to do now
        GiveUp,    ///< delete the new participant: the old one stays
        DropOld,   ///< delete the old participant and take the new one's endpoints
        AskAgain,  ///< send every robot's join request through the new participant
        Done,      ///< the world gave the new participant every robot: beacon again
    };
    explicit ParticipantMove(long long sinceNs) : sinceNs_(sinceNs) {}
    /// At `nowNs`: whether the new participant hears the world, whether the participant now in use still
    /// sees the old one, and whether the world gave it every robot.
    Step observe(long long nowNs, bool newHearsWorld, bool oldStillSeen, bool granted);
    /// Whether the robots are to keep silent now, and since when.
    bool silent() const { return phase_ == Phase::Dropped || phase_ == Phase::Asked; }
    long long silentSinceNs() const { return silentSinceNs_; }

  private:
    enum class Phase { Beside, Dropped, Asked, Over };
    Phase phase_ = Phase::Beside;
    long long sinceNs_;  ///< when the phase began
    long long silentSinceNs_ = 0;
};

class JoinStep {
  public:
    /// `token`: unique to this process; `id`: the robot id it was started with (none: ask the world for one);
    /// `sinceNs`: when we first asked; `patience`: how long to wait before joining again as a new participant
    /// (none: wait for as long as the process may run).
    JoinStep(std::string token, std::optional<std::uint32_t> id, long long sinceNs,
             std::optional<RejoinPatience> patience)
        : token_(std::move(token)), id_(id), sinceNs_(sinceNs), patience_(patience) {}

    /// The request that announces us (and asks for an id when we have none), saying that `heard` of our
    /// `startNeighbours` have been heard (-1: our start is not known yet).
    /// `heardByMonitor`: the monitor matches this process's telemetry and every-beacon writers.
    msg::JoinRequest request(std::int32_t startNeighbours = -1, std::uint32_t heard = 0,
                             bool heardByMonitor = false) const;
    /// The world's assignments believed since the last call: the one for our token gives our id.
    void assigned(const std::vector<msg::Assignment>& believed);

    enum class State {
        Waiting,  ///< the run control, the whole map or our id has not come yet
        Ready,    ///< all three are here: the robot can be built
        RunOver,  ///< the world has stopped the run before we could take part
        GiveUp,   ///< not all of it within the patience: join again as a new participant
    };
    /// `discovered`: the participants discovery has found so far.
    State state(const std::optional<msg::RunControl>& control, bool mapComplete, long long nowNs,
                std::size_t discovered = 0) const;
    /// Our robot id, once we have one.
    std::optional<std::uint32_t> id() const { return id_; }

  private:
    std::string token_;
    std::optional<std::uint32_t> id_;
    long long sinceNs_;
    std::optional<RejoinPatience> patience_;
};

}  // namespace swarm::agent
