#pragma once
/// summary.json of a distributed run, from what the monitor recorded and took: the record's last sample,
/// the agents' telemetry, the run control and the monitor's own figures. Pure: no DDS, no files.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "swarm/config/scenario.hpp"
#include "swarm/monitor/checkpoint.hpp"
#include "swarm/monitor/monitor_options.hpp"
#include "swarm/monitor/node_links.hpp"
#include "swarm/monitor/robot_tracks.hpp"
#include "swarm/record/run_record.hpp"
#include "swarm_msgs.h"

namespace swarm::monitor {

struct SummaryInputs {
    const config::ScenarioSpec& spec;
    const msg::RunControl& control;
    const std::vector<record::TickSample>& series;  ///< not empty
    std::optional<int> convergenceTick;
    const std::map<std::uint32_t, msg::Telemetry>& telemetry;  ///< each agent's last
    /// Each agent's first telemetry of tick kSteadyStateFromTick or later (steadyStateBeaconsPerTick).
    const std::map<std::uint32_t, msg::Telemetry>& telemetryAtSteadyState;
    const Checkpoint& figures;  ///< the monitor's, over every monitor of the run
    const MonitorOptions& options;
    const std::vector<double>& beaconAgesMs;  ///< of the beacons this monitor received
    int ticksMissingAtEnd = 0;                ///< after the record's last sample, for a monitor started late
    std::vector<std::uint32_t> unheardSinceRestart{};  ///< RobotTracks::unheardSinceResume at the end
    std::size_t agentProcesses = 0;                    ///< dds::Roster::speakers at the end
    const NodeLinks* nodeLinks = nullptr;              ///< delivery between the robots' nodes, when known
    std::optional<LongestSilence> longestSilence{};    ///< RobotTracks::longestSilence at the end
};

record::RunSummary summarizeRun(const SummaryInputs& in);

/// The tick from which a run counts as settled for its steady-state figures: discovery and the first
/// spreading moves are over by then in the scale benchmark's runs (docs/dds.md, Scale).
inline constexpr unsigned kSteadyStateFromTick = 50;

/// In-range beacons the whole swarm's agents received per tick from the steady state on: each agent's
/// beacons_received between its first telemetry at or after kSteadyStateFromTick (`atSteadyState`) and its
/// last (`last`), over the ticks between the two, summed over the agents. Nothing when no agent sent
/// telemetry twice in that stretch (a short run, or a monitor restarted after it began).
std::optional<double> steadyStateBeaconsPerTick(const std::map<std::uint32_t, msg::Telemetry>& atSteadyState,
                                                const std::map<std::uint32_t, msg::Telemetry>& last);

/// When agents had to skip ticks, the line that says how many of theirs, for the end of the run: the host
/// did not keep their period, so the run's figures are not the controller's alone (a BAPS run with 5 of
/// 3,600 skipped moved 12 % less). Nothing when none was skipped or the run is not distributed.
std::optional<std::string> hostLagWarning(const record::RunSummary& summary);

/// The monitor's last words on a run: when it converged (and, for a run that went on after converging, how
/// far it ran) or that it ended unconverged, its coverage and who was alive.
std::string endOfRunLine(const record::RunSummary& summary);

/// The beacon loss the agents have measured so far (sequence gaps over heard + lost).
double measuredLoss(const std::map<std::uint32_t, msg::Telemetry>& telemetry);

}  // namespace swarm::monitor
