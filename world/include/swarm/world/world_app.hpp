#pragma once
/// swarm-world: owns the run. It publishes the scenario and the run clock (RunControl) and the area
/// map as tiles (both transient-local, so late joiners get the current state), gives ids to agents
/// that ask, starts the clock when the swarm has joined, runs the dynamic-area and failure schedule on
/// that clock and republishes only the tiles that changed. With joinSettleSeconds the swarm's size is
/// not known in advance: the run control is first published at the start, with the count that joined.

#include <utility>

#include "swarm/world/world_options.hpp"

namespace swarm::world {

class WorldApp {
  public:
    explicit WorldApp(WorldOptions options) : options_(std::move(options)) {}
    /// 0 after a normal end, 1 on a DDS failure or when the swarm did not assemble in time, 2 on a bad
    /// scenario (nothing started).
    int run();

  private:
    WorldOptions options_;
};

}  // namespace swarm::world
