#pragma once
/// The run's state as agents and the monitor take it: run control, area tiles and assignments are believed
/// only from the run's world, and tiles only when they fit the map (docs/dds.md, "Bad data from the
/// network").

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <optional>
#include <string>
#include <vector>

#include "swarm/dds/area_tiles.hpp"
#include "swarm/dds/pheromone_tiles.hpp"
#include "swarm/dds/sample_check.hpp"
#include "swarm_msgs.h"

namespace swarm::dds {

class EndpointBatch;
class Node;

/// The readers of the world's three state topics: run control, area tiles, assignments.
struct StateReaders {
    eprosima::fastdds::dds::DataReader* control = nullptr;
    eprosima::fastdds::dds::DataReader* tiles = nullptr;
    eprosima::fastdds::dds::DataReader* assignments = nullptr;
};
/// The three on `subscriber` with the state reader profile, each made through `made` (a failure is its
/// status, and that reader nullptr).
StateReaders stateReadersOn(Node& node, eprosima::fastdds::dds::Subscriber* subscriber, EndpointBatch& made);

/// Reads the world's three state topics. Every refusal is counted in the given Refusals and the first of
/// each sender and fault logged, as `who`. Run control of another run id than `identity`'s (when the
/// process was told its run) or than the first believed is refused too.
class StateIntake {
  public:
    StateIntake(const StateReaders& readers, const Presence& presence, Refusals& refusals, std::string who,
                const std::optional<RunIdentity>& identity = std::nullopt)
        : readers_(readers),
          presence_(&presence),
          world_(identity && identity->worldByParticipant ? WorldSource(identity->runId) : WorldSource()),
          runId_(identity ? std::optional<std::string>(identity->runId) : std::nullopt),
          refusals_(refusals),
          who_(std::move(who)) {}

    /// Reads from these readers, and this presence, from now on: those of a participant made again. What it
    /// believes of the world (WorldSource) stays.
    void readFrom(const StateReaders& readers, const Presence& presence) {
        readers_ = readers;
        presence_ = &presence;
    }

    /// Takes every sample the readers hold: the newest run control into `control`, tiles into `area`,
    /// assignments into `roster` (who the world let in, and as which robot). Returns the assignments it
    /// believed, in which an agent finds its own.
    std::vector<msg::Assignment> take(std::optional<msg::RunControl>& control, AreaAssembler& area,
                                      Roster& roster);
    /// Takes the pheromone tiles `reader` holds into `field` (BAPS), believed from the run's world only.
    void takePheromone(eprosima::fastdds::dds::DataReader* reader, PheromoneAssembler& field);
    /// How many times the run's world was followed by a restarted one (WorldSource).
    int worldRestarts() const { return world_.successions(); }
    /// Whether the run's world has left the domain and no world has spoken since (WorldSource::gone).
    bool worldGone() const { return world_.gone(*presence_); }

  private:
    bool fromWorld(const eprosima::fastdds::dds::SampleInfo& info, const char* what);
    void applyTile(AreaAssembler& area, const msg::AreaTile& tile,
                   const eprosima::fastdds::dds::SampleInfo& info);
    void refuse(SampleFault fault, const SenderKey& sender, const char* what);

    StateReaders readers_;
    const Presence* presence_;
    WorldSource world_;
    std::optional<std::string> runId_;  ///< the run this process was told it belongs to
    Refusals& refusals_;
    std::string who_;
};

}  // namespace swarm::dds
