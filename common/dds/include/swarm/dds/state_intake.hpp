#pragma once
/// The run's state as agents and the monitor take it: run control, area tiles and assignments are believed
/// only from the run's world, and tiles only when they fit the map (docs/dds.md, "Bad data from the
/// network").

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <string>

#include "swarm/dds/area_tiles.hpp"
#include "swarm/dds/sample_check.hpp"
#include "swarm_msgs.h"

namespace swarm::dds {

/// Every refusal is counted in the given Refusals and the first of each sender and fault logged, as `who`.
class StateIntake {
  public:
    StateIntake(Refusals& refusals, std::string who) : refusals_(refusals), who_(std::move(who)) {}

    /// True when the sample is the world's (run control, an assignment); otherwise counted.
    bool fromWorld(const eprosima::fastdds::dds::SampleInfo& info, const char* what);
    /// Applies a tile of the world's to `area`; a foreign or malformed one is counted.
    void applyTile(AreaAssembler& area, const msg::AreaTile& tile,
                   const eprosima::fastdds::dds::SampleInfo& info);

  private:
    void refuse(SampleFault fault, const SenderKey& sender, const char* what);

    WorldSource world_;
    Refusals& refusals_;
    std::string who_;
};

}  // namespace swarm::dds
