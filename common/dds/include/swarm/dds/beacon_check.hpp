#pragma once
/// Whether a received beacon can be believed (docs/dds.md, "Bad data from the network"). Pure: no DDS
/// types, so that it is unit-tested without a participant.

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>

namespace swarm::dds {


/// Why a beacon was refused; faultName() gives the key used in summary.json's `network.rejected`.
enum class BeaconFault { NotFinite, OffMap, ImplausibleMove, UnknownId, Impersonation };
inline constexpr int kBeaconFaultKinds = 5;
const char* faultName(BeaconFault fault);
/// A sender key as 24 hex digits, for logs.
std::string hexOf(const std::array<std::uint8_t, 12>& key);

/// What a beacon claims, in cells (x, y: position; vx, vy: its robot's last move).
struct BeaconClaim {
    std::uint32_t agentId = 0;
    double x = 0.0;
    double y = 0.0;
    double vx = 0.0;
    double vy = 0.0;
};

/// The participant a sample came from: the 12-byte prefix of its writer's GUID (a robot that changes
/// cells writes through two writers of one participant for a while).
using SenderKey = std::array<std::uint8_t, 12>;

/// Who speaks for which robot: the world's assignments (robot id -> the participant that joined as it).
using Roster = std::map<std::uint32_t, SenderKey>;

/// The verdict on one beacon.
struct BeaconVerdict {
    std::optional<BeaconFault> fault;  ///< nullopt: believe it
    bool firstOfItsKind = false;       ///< the first refusal for this sender and fault: log it
};

/// Refuses beacons whose numbers are not finite, whose position is off the map (by more than a cell),
/// whose last move is longer than `maxMoveCells`, that come from another participant than the one the
/// world gave their robot id to, or whose id is neither assigned nor one of the run's (0..agents-1). An id
/// of the run not in the roster yet is believed: its assignment can reach us after its first beacons (at
/// 100 agents under load, for seconds). Counts every refusal.
class BeaconCheck {
  public:
    BeaconCheck(double mapWidthCells, double mapHeightCells, double maxMoveCells, std::uint32_t agents);

    /// The check every swarm-dvf process applies: moves up to 1.5 x the robots' speed (a robot moves at
    /// most its speed in a tick).
    static BeaconCheck forRun(double mapWidthCells, double mapHeightCells, double speedCellsPerTick,
                              std::uint32_t agents);

    BeaconVerdict check(const BeaconClaim& claim, const SenderKey& sender, const Roster& roster);

    std::uint64_t rejected(BeaconFault fault) const { return rejected_[static_cast<int>(fault)]; }
    std::uint64_t rejectedTotal() const;
    const std::array<std::uint64_t, kBeaconFaultKinds>& rejectedByFault() const { return rejected_; }

  private:
    BeaconVerdict refuse(BeaconFault fault, const SenderKey& sender);

    double width_;
    double height_;
    double maxMove_;
    std::uint32_t agents_;
    std::set<std::pair<SenderKey, int>> reported_;
    std::array<std::uint64_t, kBeaconFaultKinds> rejected_{};
};

}  // namespace swarm::dds
