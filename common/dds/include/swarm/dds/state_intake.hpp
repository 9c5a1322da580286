#pragma once
/// The run's state as agents and the monitor take it: run control, area tiles and assignments are believed
/// only from the run's world, and tiles only when they fit the map (docs/dds.md, "Bad data from the
/// network").

#include <optional>
#include <string>
#include <vector>

#include "swarm/dds/area_tiles.hpp"
#include "swarm/dds/heard.hpp"
#include "swarm/dds/pheromone_tiles.hpp"
#include "swarm/dds/sample_check.hpp"
#include "swarm_msgs.h"

namespace swarm::dds {

/// Believes the world's three state topics, as its ports heard them. Every refusal is counted in the given
/// Refusals and the first of each sender and fault logged, as `who`. Run control of another run id than
/// `identity`'s (when the process was told its run) or than the first believed is refused too.
class StateIntake {
  public:
    StateIntake(const Presence& presence, Refusals& refusals, std::string who,
                const std::optional<RunIdentity>& identity = std::nullopt)
        : presence_(&presence),
          world_(identity && identity->worldByParticipant ? WorldSource(identity->runId) : WorldSource()),
          runId_(identity ? std::optional<std::string>(identity->runId) : std::nullopt),
          refusals_(refusals),
          who_(std::move(who)) {}

    /// Judges senders by this presence from now on: that of a participant made again. What it believes of
    /// the world (WorldSource) stays.
    void readFrom(const Presence& presence) { presence_ = &presence; }

    /// Believes what was `heard`: the newest run control into `control`, tiles into `area`, assignments
    /// into `roster` (who the world let in, and as which robot). Returns the assignments it believed, in
    /// which an agent finds its own.
    std::vector<msg::Assignment> take(const HeardState& heard, std::optional<msg::RunControl>& control,
                                      AreaAssembler& area, Roster& roster);
    /// The pheromone tiles `heard` into `field` (BAPS), believed from the run's world only.
    void takePheromone(const std::vector<Heard<msg::PheromoneTile>>& heard, PheromoneAssembler& field);
    /// How many times the run's world was followed by a restarted one (WorldSource).
    int worldRestarts() const { return world_.successions(); }
    /// Whether the run's world has left the domain and no world has spoken since (WorldSource::gone).
    bool worldGone() const { return world_.gone(*presence_); }

  private:
    bool fromWorld(const SenderKey& sender, const char* what);
    void refuse(SampleFault fault, const SenderKey& sender, const char* what);

    const Presence* presence_;
    WorldSource world_;
    std::optional<std::string> runId_;  ///< the run this process was told it belongs to
    Refusals& refusals_;
    std::string who_;
};

}  // namespace swarm::dds
