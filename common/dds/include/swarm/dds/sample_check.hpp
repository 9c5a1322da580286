#pragma once
/// Whether a received sample can be believed (docs/dds.md, "Bad data from the network"). Pure: no DDS
/// types, so that it is unit-tested without a participant.

#include <array>
#include <cstdint>
#include <initializer_list>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace swarm::dds {

/// Why a sample was refused; faultName() gives the key used in summary.json's `network.rejected`.
enum class SampleFault {
    NotFinite,        ///< a number that is NaN or infinite
    OffMap,           ///< a position more than a cell off the map
    ImplausibleMove,  ///< a last move longer than a robot can make
    UnknownId,        ///< a robot id neither assigned nor of the run
    Impersonation,    ///< a robot id the world gave to another participant
    ForeignState,     ///< run control, an area tile or an assignment not from the run's world
    BadTile,          ///< an area or pheromone tile that does not fit the map
    BadTick,          ///< a tick the run has not reached, long past, or one its robot has spoken for already
};
inline constexpr int kSampleFaultKinds = 8;
const char* faultName(SampleFault fault);

/// The participant a sample came from: the 12-byte prefix of its writer's GUID (a robot that changes
/// cells writes through two writers of one participant for a while).
using SenderKey = std::array<std::uint8_t, 12>;
/// A sender key as 24 hex digits, for logs and state files.
std::string hexOf(const SenderKey& key);
/// The key `hex` (24 hex digits, as hexOf writes them) names; nullopt for anything else.
std::optional<SenderKey> senderKeyFromHex(const std::string& hex);

/// Who speaks for which robot: the world's word (its assignments: robot id -> the participant that joined
/// as it) and, for an id of the run that no assignment has reached yet (under load a robot's beacons can
/// arrive seconds before its assignment: at 100 agents, for seconds), the participant that spoke for it
/// first. The world's word replaces a first speaker.
class Roster {
  public:
    Roster() = default;
    Roster(std::initializer_list<std::pair<const std::uint32_t, SenderKey>> assigned) : assigned_(assigned) {}

    /// The world gave `agentId` to `participant`.
    void assign(std::uint32_t agentId, const SenderKey& participant);
    /// The participant the world gave `agentId` to, if it did.
    std::optional<SenderKey> holderOf(std::uint32_t agentId) const;
    /// Whether `sender` may speak for robot `agentId`: the id is assigned to it, or is one of the run's
    /// (0..`agents`-1), not assigned yet, and `sender` is the first to speak for it (which this call
    /// records). nullopt: it may.
    std::optional<SampleFault> admit(std::uint32_t agentId, const SenderKey& sender, std::uint32_t agents);
    /// The participants that speak for robots (assigned or admitted): the agent processes, when several
    /// robots share one.
    std::size_t speakers() const;

  private:
    std::map<std::uint32_t, SenderKey> assigned_;
    std::map<std::uint32_t, SenderKey> firstSpeakers_;
};

/// Refused samples, counted per fault. count() says whether a refusal is the first of its sender and
/// fault, so that each is logged once and a flood of them is not.
class Refusals {
  public:
    /// Counts one refusal; true when it is the first of this sender and fault.
    bool count(SampleFault fault, const SenderKey& sender);
    std::uint64_t of(SampleFault fault) const { return counts_[static_cast<int>(fault)]; }
    const std::array<std::uint64_t, kSampleFaultKinds>& byFault() const { return counts_; }
    /// These counts and `other`'s, fault by fault.
    std::array<std::uint64_t, kSampleFaultKinds> plus(const Refusals& other) const;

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
    long long tick = 0;  ///< the tick the beacon says it is of
};

/// Refuses beacons whose numbers are not finite, whose position is off the map (by more than a cell),
/// whose last move is longer than `maxMoveCells`, whose id is neither assigned nor one of the run's
/// (0..agents-1), that are of a tick more than one ahead of the reader's (its clock may trail the sender's by
/// a tick; a beacon from further ahead would sit in the perception's latency queue for ever), or that come
/// from another participant than the one the roster admits for their id.
class BeaconCheck {
  public:
    BeaconCheck(double mapWidthCells, double mapHeightCells, double maxMoveCells, std::uint32_t agents);

    /// The check every swarm-dvf process applies: moves up to 1.5 x the robots' speed (a robot moves at
    /// most its speed in a tick).
    static BeaconCheck forRun(double mapWidthCells, double mapHeightCells, double speedCellsPerTick,
                              std::uint32_t agents);

    /// nullopt: believe it. `nowTick`: the reader's tick.
    std::optional<SampleFault> check(const BeaconClaim& claim, const SenderKey& sender, Roster& roster,
                                     long long nowTick) const;

  private:
    double width_;
    double height_;
    double maxMove_;
    std::uint32_t agents_;
};

/// Who is on the domain, as discovery reported it: participants found, and those that have left (lease
/// expired, or gone cleanly). Filled from a middleware thread, read from the main loop.
class Presence {
  public:
    void arrived(const SenderKey& participant);
    void left(const SenderKey& participant);
    /// Discovered and not left since.
    bool isHere(const SenderKey& participant) const;
    /// Left, and not discovered again since.
    bool hasLeft(const SenderKey& participant) const;
    /// How many are here now.
    std::size_t count() const;

  private:
    mutable std::mutex mutex_;
    std::set<SenderKey> here_;
    std::set<SenderKey> left_;
};

/// What a process is told of its run at start (`--run-id`): the run's id and, unless the run is secured (its
/// certificates tell the world instead), that the world is known by its participant (worldPrefix).
struct RunIdentity {
    std::string runId;
    bool worldByParticipant = true;
};

/// How many times a run's world may be started (the first and its restarts) and still be known by its
/// participant (worldPrefix).
inline constexpr int kWorldIncarnations = 16;

/// The GUID prefix the world of run `runId` takes in its `incarnation` (0: the first, k: its k-th restart),
/// derived from the run id alone, so that every process told the run id at start knows the world's
/// participant before it hears from it (docs/dds.md, "Run identity"). eProsima's vendor id first; the rest
/// from FNV-1a of the run id and the incarnation, so that no two processes share the eight bytes by which
/// Fast DDS tells a process (Guid.h, is_on_same_process_as). Not under DDS Security, whose authentication
/// derives every participant's prefix from its certificate.
SenderKey worldPrefix(const std::string& runId, int incarnation);

/// The run's world: the participant whose run control, area tiles and assignments are believed.
///
/// Told the run's id (`swarm run`, the container swarm: every process is given it at start), only a
/// participant that is one of that run's worlds (worldPrefix of an incarnation) is, from the very first
/// sample: a participant that speaks before the world starts, or a second run on the same domain, is refused.
///
/// Without it (processes started by hand), the first of those samples a process takes names it (the world
/// is the first participant of a run and publishes them durably, so that sample is the world's unless
/// another participant spoke before the world existed); every later one must come from the same participant,
/// until that participant has left the domain: then the first to speak after it is the world (a restarted
/// world, which waits a lease before it speaks; docs/dds.md, "When a process dies").
class WorldSource {
  public:
    WorldSource() = default;
    /// The world of run `runId`: one of its incarnations' participants.
    explicit WorldSource(const std::string& runId);

    /// True when `sender` is the run's world (naming it when none is known yet, or when the one known has
    /// left).
    bool believe(const SenderKey& sender, const Presence& presence);
    /// How many times a world that left was followed by another.
    int successions() const { return successions_; }
    /// Whether the world it believes has left the domain (and no other has spoken as the world since).
    bool gone(const Presence& presence) const { return world_ && presence.hasLeft(*world_); }

  private:
    std::vector<SenderKey> worlds_;  ///< told the run: every participant its world may be
    std::optional<SenderKey> world_;
    int successions_ = 0;
};

}  // namespace swarm::dds
