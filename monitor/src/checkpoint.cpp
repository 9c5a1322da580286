#include "swarm/monitor/checkpoint.hpp"

#include <filesystem>
#include <map>
#include <sstream>

#include "swarm/core/file.hpp"
#include "swarm/dds/node_key.hpp"

namespace swarm::monitor {

namespace {
constexpr const char* kFormat = "swarm-monitor-checkpoint 1";
}  // namespace

std::string checkpointPath(const std::string& dir) {
    return (std::filesystem::path(dir) / "monitor.state").string();
}

std::string savedControlPath(const std::string& dir) {
    return (std::filesystem::path(dir) / "monitor.control").string();
}

std::string savedTelemetryPath(const std::string& dir) {
    return (std::filesystem::path(dir) / "monitor.telemetry").string();
}

core::Status saveCheckpoint(const Checkpoint& c, const std::string& path) {
    std::ostringstream out;
    out.precision(17);
    out << kFormat << "\nrun_id " << c.runId << "\nboot_ns " << c.bootNs << "\nrestarts " << c.restarts
        << "\nworld_restarts " << c.worldRestarts << "\nbeacons_at_monitor " << c.beaconsAtMonitor
        << "\nin_range_expected " << c.inRangeExpected << "\nin_range_heard " << c.inRangeHeard << "\n";
    if (c.allJoinedSeconds) {
        out << "all_joined_seconds " << *c.allJoinedSeconds << "\n";
    }
    if (c.convergenceTick) {
        out << "convergence_tick " << *c.convergenceTick << "\n";
    }
    for (int k = 0; k < dds::kSampleFaultKinds; ++k) {
        out << "refused " << dds::faultName(static_cast<dds::SampleFault>(k)) << " " << c.refusedAtMonitor[k]
            << "\n";
    }
    for (const auto& [pair, count] : c.betweenNodes) {
        out << "between_nodes " << pair.first << " " << pair.second << " " << count.expected << " "
            << count.heard << "\n";
    }
    return core::replaceFile(path, out.str());
}

core::Result<std::optional<Checkpoint>> loadCheckpoint(const std::string& path) {
    Checkpoint c;
    std::map<std::string, core::ValueReader> readers = {
        {"run_id", core::into(c.runId)},
        {"boot_ns", core::into(c.bootNs)},
        {"restarts", core::into(c.restarts)},
        {"world_restarts", core::into(c.worldRestarts)},
        {"beacons_at_monitor", core::into(c.beaconsAtMonitor)},
        {"in_range_expected", core::into(c.inRangeExpected)},
        {"in_range_heard", core::into(c.inRangeHeard)},
        {"all_joined_seconds", core::into(c.allJoinedSeconds)},
        {"convergence_tick", core::into(c.convergenceTick)},
        {"refused",
         [&c](std::istream& in) {
             std::string fault;
             std::uint64_t count = 0;
             in >> fault >> count;
             for (int k = 0; in && k < dds::kSampleFaultKinds; ++k) {
                 if (fault == dds::faultName(static_cast<dds::SampleFault>(k))) {
                     c.refusedAtMonitor[k] = count;
                     return true;
                 }
             }
             return false;
         }},
        {"between_nodes",
         [&c](std::istream& in) {
             std::string from;
             std::string to;
             NodeLinks::Count count;
             in >> from >> to >> count.expected >> count.heard;
             if (!in || !dds::isNodeName(from) || !dds::isNodeName(to) || count.heard > count.expected) {
                 return false;
             }
             c.betweenNodes[{from, to}] = count;
             return true;
         }},
    };
    const auto present = core::readStateFile(path, kFormat, "a monitor checkpoint", readers);
    if (!present || !present.value()) {
        return present ? core::Result<std::optional<Checkpoint>>(std::nullopt) : core::Error{present.error()};
    }
    if (c.runId.empty() || c.restarts < 0 || c.worldRestarts < 0) {
        return core::Error{path + ": names no run_id, or counts restarts below 0"};
    }
    return std::optional<Checkpoint>(std::move(c));
}

}  // namespace swarm::monitor
