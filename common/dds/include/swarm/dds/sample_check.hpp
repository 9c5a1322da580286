#pragma once
/// Whether a received sample can be believed (docs/dds.md, "Bad data from the network"). Pure: no DDS
/// types, so that it is unit-tested without a participant.

#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <utility>

namespace swarm::dds {

/// Why a sample was refused; faultName() gives the key used in summary.json's `network.rejected`.
enum class SampleFault {
    NotFinite,        ///< a number that is NaN or infinite
    OffMap,           ///< a position more than a cell off the map
    ImplausibleMove,  ///< a last move longer than a robot can make
    UnknownId,        ///< a robot id neither assigned nor of the run
    Impersonation,    ///< a robot id the world gave to another participant
    ForeignState,     ///< run control, an area tile or an assignment not from the run's world
    BadTile,          ///< an area tile that does not fit the map
};
inline constexpr int kSampleFaultKinds = 7;
const char* faultName(SampleFault fault);

/// The participant a sample came from: the 12-byte prefix of its writer's GUID (a robot that changes
/// cells writes through two writers of one participant for a while).
using SenderKey = std::array<std::uint8_t, 12>;
/// A sender key as 24 hex digits, for logs.
std::string hexOf(const SenderKey& key);

/// Who speaks for which robot: the world's assignments (robot id -> the participant that joined as it).
using Roster = std::map<std::uint32_t, SenderKey>;

/// Refused samples, counted per fault. count() says whether a refusal is the first of its sender and
/// fault, so that each is logged once and a flood of them is not.
class Refusals {
  public:
    /// Counts one refusal; true when it is the first of this sender and fault.
    bool count(SampleFault fault, const SenderKey& sender);
    std::uint64_t of(SampleFault fault) const { return counts_[static_cast<int>(fault)]; }
    const std::array<std::uint64_t, kSampleFaultKinds>& byFault() const { return counts_; }

  private:
    std::set<std::pair<SenderKey, int>> reported_;
    std::array<std::uint64_t, kSampleFaultKinds> counts_{};
};

/// What a beacon claims, in cells (x, y: position; vx, vy: its robot's last move).
struct BeaconClaim {
    std::uint32_t agentId = 0;
    double x = 0.0;
    double y = 0.0;
    double vx = 0.0;
    double vy = 0.0;
};

/// Refuses beacons whose numbers are not finite, whose position is off the map (by more than a cell),
/// whose last move is longer than `maxMoveCells`, that come from another participant than the one the
/// world gave their robot id to, or whose id is neither assigned nor one of the run's (0..agents-1). An id
/// of the run not in the roster yet is believed: its assignment can reach us after its first beacons (at
/// 100 agents under load, for seconds).
class BeaconCheck {
  public:
    BeaconCheck(double mapWidthCells, double mapHeightCells, double maxMoveCells, std::uint32_t agents);

    /// The check every swarm-dvf process applies: moves up to 1.5 x the robots' speed (a robot moves at
    /// most its speed in a tick).
    static BeaconCheck forRun(double mapWidthCells, double mapHeightCells, double speedCellsPerTick,
                              std::uint32_t agents);

    /// nullopt: believe it.
    std::optional<SampleFault> check(const BeaconClaim& claim, const SenderKey& sender,
                                     const Roster& roster) const;

  private:
    double width_;
    double height_;
    double maxMove_;
    std::uint32_t agents_;
};

/// Whether `sender` may speak for robot `agentId`: the id is assigned to it, or is one of the run's
/// (0..agents-1) and not assigned yet. nullopt: it may.
std::optional<SampleFault> speakerFault(std::uint32_t agentId, const SenderKey& sender, const Roster& roster,
                                        std::uint32_t agents);

/// Participants that have left the domain (lease expired, or gone cleanly), as discovery reported them.
/// Filled from a middleware thread, read from the main loop.
class Departures {
  public:
    void add(const SenderKey& participant);
    bool contains(const SenderKey& participant) const;

  private:
    mutable std::mutex mutex_;
    std::set<SenderKey> left_;
};

/// The run's world: the participant whose run control, area tiles and assignments are believed. The
/// first of those samples a process takes names it (the world is the first participant of a run and
/// publishes them durably, so that sample is the world's unless another participant spoke before the world
/// existed: only DDS Security closes that gap); every later one must come from the same participant, until
/// that participant has left the domain: then the first to speak after it is the world (a restarted world,
/// which waits a lease before it speaks; docs/dds.md, "When a process dies").
class WorldSource {
  public:
    /// True when `sender` is the run's world (naming it when none is known yet, or when the one known has
    /// left).
    bool believe(const SenderKey& sender, const Departures& departed);
    /// How many times a world that left was followed by another.
    int successions() const { return successions_; }

  private:
    std::optional<SenderKey> world_;
    int successions_ = 0;
};

}  // namespace swarm::dds
