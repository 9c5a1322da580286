#pragma once
/// The agent's part in the swarm's assembly (docs/dds.md, "Assembly"): until tick 0, which of the robots that
/// start within its d_max it has heard, and the newest beacon of each robot heard meanwhile, for the robot's
/// first decision. Pure: the beacons come in believed already (BeaconIntake::screen).

#include <cstdint>
#include <map>
#include <set>
#include <span>
#include <vector>

#include "swarm/core/area_grid.hpp"
#include "swarm/dds/heard.hpp"
#include "swarm/dds/sample_check.hpp"
#include "swarm_msgs.h"

namespace swarm::agent {

/// A beacon taken before tick 0, with the participant that sent it.
using KeptBeacon = dds::Heard<msg::Beacon>;

class StartHearing {
  public:
    /// Robot `self` stands at `position`; `starts` are the run's start positions by robot id; its start
    /// neighbours are the other robots whose start is within `dMaxCells` of `position`.
    StartHearing(std::uint32_t self, const core::Vec2& position, std::span<const core::Vec2> starts,
                 double dMaxCells);

    /// A believed beacon, taken before tick 0, of one of the run's robots.
    void heard(const msg::Beacon& b, const dds::SenderKey& sender);

    /// The start neighbours not heard although they joined (the world's assignments, by id, with when we
    /// learned of each) more than `patienceNs` ago and more than `patienceNs` after `listeningSinceNs`: the
    /// secured handshake between us is lost, for good in Fast DDS 2.9.1 (docs/security.md). Of such a pair,
    /// the higher id answers for it at once, the lower only after twice the patience, so that usually one
    /// process, not two, joins again.
    std::vector<std::uint32_t> deafTo(const std::map<std::uint32_t, long long>& joinedAtNs, long long nowNs,
                                      long long listeningSinceNs, long long patienceNs) const;

    std::uint32_t neighbours() const { return static_cast<std::uint32_t>(neighbours_.size()); }
    std::uint32_t neighboursHeard() const { return static_cast<std::uint32_t>(heardNeighbours_.size()); }

    /// The newest beacon of each robot heard, by id; empties the keep.
    std::vector<KeptBeacon> takeKept();

  private:
    std::uint32_t self_;
    std::set<std::uint32_t> neighbours_;
    std::set<std::uint32_t> heardNeighbours_;
    std::map<std::uint32_t, KeptBeacon> kept_;
};

}  // namespace swarm::agent
