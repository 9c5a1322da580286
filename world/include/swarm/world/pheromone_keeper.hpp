#pragma once
/// The shared pheromone field of a distributed BAPS run, which the world owns: the robots' deposits come in
/// over DDS, and once a tick is half over the world lays them and steps the field (the same
/// core::PheromoneField code as swarm sim), so that the agents have it before they decide the next tick.
/// Pure: no DDS, no clock (docs/controllers.md, "BAPS across processes").

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "swarm/core/pheromone.hpp"
#include "swarm/dds/sample_check.hpp"

namespace swarm::world {

class PheromoneKeeper {
  public:
    /// How far behind the field's tick a deposit may still come: it is then laid at the next step, late.
    static constexpr long long kLateTicks = 10;

    PheromoneKeeper(const core::AreaGrid& area, const core::PheromoneParams& params);

    /// Robot `id` says it laid its deposit of `tick` at `pos`; `now` is the run's tick. Refused, with the
    /// fault: a tick past `now`, kLateTicks or more behind the field, or one this robot has deposited for
    /// already (BadTick); a position not finite (NotFinite) or more than a cell off the map (OffMap).
    std::optional<dds::SampleFault> offer(std::uint32_t id, long long tick, const core::Vec2& pos,
                                          long long now);

    /// Steps the field through `tick`: for each tick not stepped yet, the deposits offered for it or for an
    /// earlier one are laid, then one step of diffusion and evaporation on `area` as it is now. False when
    /// there was no tick to step.
    bool stepThrough(long long tick, const core::AreaGrid& area);

    const core::PheromoneField& field() const { return field_; }
    /// The last tick stepped; 0 before the first.
    long long steppedThrough() const { return stepped_; }
    /// Deposits laid one or more steps after their tick's (they arrived after the world had stepped it).
    std::uint64_t lateDeposits() const { return late_; }

  private:
    struct Deposit {
        long long tick;
        core::Vec2 pos;
    };
    core::PheromoneParams params_;
    core::PheromoneField field_;
    std::vector<Deposit> pending_;
    std::map<std::uint32_t, long long> lastTickOf_;  ///< per robot, the newest tick it deposited for
    long long stepped_ = 0;
    std::uint64_t late_ = 0;
};

}  // namespace swarm::world
