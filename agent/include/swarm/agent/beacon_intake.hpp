#pragma once
/// The agent's "hear" part: what it does with each beacon its readers take, before the perception decides
/// what the robot perceives. Pure: the beacon arrives as its message and its sender's key, no DDS entity.

#include <cstdint>
#include <unordered_map>

#include "swarm/agent/beacon_counters.hpp"
#include "swarm/core/perception.hpp"
#include "swarm/dds/sample_check.hpp"
#include "swarm_msgs.h"

namespace swarm::agent {

/// What became of one beacon.
enum class Heard {
    Own,       ///< our own participant's writer: not a neighbour
    Refused,   ///< not to be believed (dds::BeaconCheck): counted in the refusals
    Believed,  ///< passed the checks (screen(): not offered to the perception)
    Repeat,    ///< the same beacon again, from the other cell of a neighbour's handover
    NotForUs,  ///< out of range or across a partition: never on our link
    Offered,   ///< on its way to the perception (crossing the link model, held for its latency)
};

/// Refuses and counts what cannot be believed, drops our own beacons and the second copy a neighbour's cell
/// handover sends (a restarted neighbour is a new participant whose numbering starts again: believed), and
/// offers the rest to the perception.
class BeaconIntake {
  public:
    BeaconIntake(std::uint32_t self, const dds::BeaconCheck& check, core::Perception& perception,
                 dds::Roster& roster, dds::Refusals& refusals, BeaconCounters& counters)
        : self_(self),
          check_(check),
          perception_(perception),
          roster_(roster),
          refusals_(refusals),
          counters_(counters) {}

    /// The beacon `b` from participant `sender`, taken at our tick `tick` standing at `position`; the link
    /// model draws from `rng`, our robot's stream.
    Heard take(const msg::Beacon& b, const dds::SenderKey& sender, long long tick, const core::Vec2& position,
               core::Rng& rng);
    /// take()'s checks alone, for a beacon heard before tick 0 (StartHearing): Own, Refused (counted) or
    /// Believed.
    Heard screen(const msg::Beacon& b, const dds::SenderKey& sender, long long tick);

  private:
    struct Newest {
        dds::SenderKey sender;
        std::uint64_t seq;
    };
    std::uint32_t self_;
    dds::BeaconCheck check_;
    core::Perception& perception_;
    dds::Roster& roster_;
    dds::Refusals& refusals_;
    BeaconCounters& counters_;
    std::unordered_map<std::uint32_t, Newest> newest_;  // per robot id
};

}  // namespace swarm::agent
