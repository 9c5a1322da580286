#include "swarm/monitor/run_summary.hpp"

#include <algorithm>
#include <cstdio>

#include "swarm/app/process.hpp"
#include "swarm/core/controllers.hpp"
#include "swarm/dds/link_settings.hpp"

namespace swarm::monitor {

namespace {

double percentile(std::vector<double> values, double q) {
    if (values.empty()) {
        return 0.0;
    }
    const auto k = static_cast<std::size_t>(q * static_cast<double>(values.size() - 1));
    std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
    return values[k];
}

/// Delivery and beacon age between each pair of nodes: the counts the monitor kept, the ages from each
/// robot's last telemetry.
std::vector<record::NodePairDelivery> betweenNodes(const NodeLinks& links,
                                                   const std::map<std::uint32_t, msg::Telemetry>& telemetry) {
    struct Ages {
        double sumMs = 0.0;
        std::uint64_t count = 0;
        std::uint64_t lost = 0;
    };
    std::map<NodeLinks::Pair, Ages> ages;
    for (const auto& [id, t] : telemetry) {
        const std::string* to = links.nodeOf(id);
        for (const msg::NodeDelivery& d : t.by_node()) {
            const std::string* from = links.nameOf(d.node());
            if (to != nullptr && from != nullptr) {
                Ages& a = ages[{*from, *to}];
                a.sumMs += d.beacon_age_sum_ms();
                a.count += d.beacon_ages();
                a.lost += d.beacons_lost();
            }
        }
    }
    std::map<NodeLinks::Pair, record::NodePairDelivery> rows;
    for (const auto& [pair, count] : links.total()) {
        rows[pair] = {pair.first, pair.second, count.expected, count.heard, 0.0, 0.0};
    }
    for (const auto& [pair, a] : ages) {
        record::NodePairDelivery& row = rows[pair];
        row.from = pair.first;
        row.to = pair.second;
        row.beaconAgeMeanMs = a.count > 0 ? a.sumMs / static_cast<double>(a.count) : 0.0;
        row.lossRate =
            a.count + a.lost > 0 ? static_cast<double>(a.lost) / static_cast<double>(a.count + a.lost) : 0.0;
    }
    std::vector<record::NodePairDelivery> out;
    for (auto& [pair, row] : rows) {
        out.push_back(std::move(row));
    }
    return out;
}

record::NetworkSummary networkSummary(const SummaryInputs& in) {
    record::NetworkSummary net;
    net.transport = dds::transportName(in.options.network.transport);
    net.discovery = in.options.network.discoveryServers.empty() ? "simple" : "server";
    net.ddsChosenBy = in.options.ddsChosenBy;
    net.mailboxes = in.options.network.mailboxes != dds::Mailboxes::None;
    net.security = in.options.network.securityDir ? "dds-security" : "none";
    net.agentProcesses = in.agentProcesses;
    double ageSumMs = 0.0;
    std::uint64_t ages = 0;
    for (const auto& [id, t] : in.telemetry) {
        ageSumMs += t.beacon_age_sum_ms();
        ages += t.beacon_ages();
        net.beaconsReceivedByAgents += t.beacons_received();
        net.beaconsLostByAgents += t.beacons_lost();
        net.loopOverruns += t.loop_overruns();
        for (int k = 0; k < dds::kSampleFaultKinds; ++k) {
            net.rejectedByAgents[dds::faultName(static_cast<dds::SampleFault>(k))] += t.samples_rejected()[k];
        }
    }
    for (int k = 0; k < dds::kSampleFaultKinds; ++k) {
        const auto fault = static_cast<dds::SampleFault>(k);
        net.rejectedAtMonitor[dds::faultName(fault)] = in.figures.refusedAtMonitor[k];
        net.rejectedByAgents.try_emplace(dds::faultName(fault), 0);
        net.rejectedAtWorld[dds::faultName(fault)] = in.control.rejected_at_world()[k];
    }
    net.agentLossRate = measuredLoss(in.telemetry);
    net.beaconsAtMonitor = in.figures.beaconsAtMonitor;
    net.agentBeaconAgeMeanMs = ages > 0 ? ageSumMs / static_cast<double>(ages) : 0.0;
    // Over the beacons this monitor received: a restarted one has not seen its predecessors' ages.
    net.beaconAgeP50Ms = percentile(in.beaconAgesMs, 0.50);
    net.beaconAgeP99Ms = percentile(in.beaconAgesMs, 0.99);
    net.allJoinedSeconds = in.figures.allJoinedSeconds;
    if (in.longestSilence) {
        net.longestSilence =
            record::Silence{in.longestSilence->id, app::nsToMs(in.longestSilence->ns),
                            app::nsToSeconds(in.longestSilence->endedAtNs - in.figures.bootNs)};
    }
    if (const auto perTick = steadyStateBeaconsPerTick(in.telemetryAtSteadyState, in.telemetry)) {
        net.steadyState = record::SteadyStateBeacons{kSteadyStateFromTick, *perTick};
    }
    if (in.figures.inRangeExpected > 0) {
        net.inRangeDelivery =
            static_cast<double>(in.figures.inRangeHeard) / static_cast<double>(in.figures.inRangeExpected);
    }
    if (in.nodeLinks != nullptr) {
        net.robotsByNode = in.nodeLinks->robotsByNode();
        net.betweenNodes = betweenNodes(*in.nodeLinks, in.telemetry);
    }
    return net;
}

}  // namespace

record::RunSummary summarizeRun(const SummaryInputs& in) {
    record::RunSummary s;
    const record::TickSample& last = in.series.back();
    s.scenario = in.spec.name;
    s.mode = "distributed";
    s.controller = core::controllerName(in.spec.controller);
    s.controllerParameters = in.spec.controllerParameters;
    s.seed = in.spec.seed;
    s.agents = in.spec.agents;
    s.rCovCells = in.spec.rCovCells;
    s.tickMs = app::nsToMs(in.control.tick_ns());
    s.ticks = last.tick;
    s.convergenceTick = in.convergenceTick;
    s.totalDistance = last.totalDistance;
    s.final = last.placement;
    s.alive = last.alive;
    s.link = dds::fromMessage(in.control.link());
    s.kernel = in.options.kernel;
    s.partitions = record::partitionEffects(in.series, in.spec.partitions);
    s.network = networkSummary(in);
    s.continuity = record::RecordContinuity{in.figures.restarts, in.figures.worldRestarts,
                                            record::ticksMissing(in.series) + in.ticksMissingAtEnd,
                                            in.unheardSinceRestart};
    return s;
}

std::optional<std::string> hostLagWarning(const record::RunSummary& summary) {
    if (!summary.network || summary.network->loopOverruns == 0) {
        return std::nullopt;
    }
    const double agentTicks = static_cast<double>(summary.agents) * summary.ticks;
    char line[256];
    std::snprintf(
        line, sizeof line,
        "agents fell behind their %g ms period and skipped %u of their %.0f ticks (%.2f %%); this run's "
        "figures include that (summary.json: loop_overruns)",
        summary.tickMs, summary.network->loopOverruns, agentTicks,
        agentTicks > 0 ? 100.0 * summary.network->loopOverruns / agentTicks : 0.0);
    return std::string(line);
}

std::string endOfRunLine(const record::RunSummary& summary) {
    char when[96];
    if (!summary.convergenceTick) {
        std::snprintf(when, sizeof when, "ended at tick %d", summary.ticks);
    } else if (*summary.convergenceTick < summary.ticks) {
        std::snprintf(when, sizeof when, "converged at tick %d, ran to tick %d", *summary.convergenceTick,
                      summary.ticks);
    } else {
        std::snprintf(when, sizeof when, "converged at tick %d", *summary.convergenceTick);
    }
    char line[256];
    std::snprintf(line, sizeof line, "%s; coverage %.2f %%, %d of %d agents alive", when,
                  100.0 * summary.final.coverageRate, summary.alive, summary.agents);
    std::string said = line;
    if (summary.continuity && !summary.continuity->unheardSinceRestart.empty()) {
        said += "; not heard since the monitor restarted, so known only from before it: robot";
        said += summary.continuity->unheardSinceRestart.size() > 1 ? "s" : "";
        for (std::size_t k = 0; k < summary.continuity->unheardSinceRestart.size(); ++k) {
            said += (k > 0 ? ", " : " ") + std::to_string(summary.continuity->unheardSinceRestart[k]);
        }
    }
    return said;
}

std::optional<double> steadyStateBeaconsPerTick(const std::map<std::uint32_t, msg::Telemetry>& atSteadyState,
                                                const std::map<std::uint32_t, msg::Telemetry>& last) {
    double perTick = 0.0;
    bool any = false;
    for (const auto& [id, first] : atSteadyState) {
        const auto now = last.find(id);
        // A later process of the robot counts afresh, and its counters with it: not comparable.
        if (now == last.end() || now->second.tick() <= first.tick() ||
            now->second.beacons_received() < first.beacons_received()) {
            continue;
        }
        perTick += static_cast<double>(now->second.beacons_received() - first.beacons_received()) /
                   static_cast<double>(now->second.tick() - first.tick());
        any = true;
    }
    return any ? std::optional<double>(perTick) : std::nullopt;
}

double measuredLoss(const std::map<std::uint32_t, msg::Telemetry>& telemetry) {
    std::uint64_t received = 0;
    std::uint64_t lost = 0;
    for (const auto& [id, t] : telemetry) {
        received += t.beacons_received();
        lost += t.beacons_lost();
    }
    return received + lost > 0 ? static_cast<double>(lost) / static_cast<double>(received + lost) : 0.0;
}

}  // namespace swarm::monitor
