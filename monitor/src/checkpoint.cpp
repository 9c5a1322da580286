#include "swarm/monitor/checkpoint.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "swarm/core/file.hpp"

namespace swarm::monitor {

namespace {
constexpr const char* kFormat = "swarm-monitor-checkpoint 1";
}  // namespace

std::string checkpointPath(const std::string& dir) {
    return (std::filesystem::path(dir) / "monitor.state").string();
}

core::Result<bool> saveCheckpoint(const Checkpoint& c, const std::string& path) {
    std::ostringstream out;
    out.precision(17);
    out << kFormat << "\nrun_id " << c.runId << "\nboot_ns " << c.bootNs << "\nrestarts " << c.restarts << "\nworld_restarts " << c.worldRestarts
        << "\nbeacons_at_monitor " << c.beaconsAtMonitor << "\nin_range_expected " << c.inRangeExpected
        << "\nin_range_heard " << c.inRangeHeard << "\n";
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
    const std::string partial = path + ".partial";
    {
        std::ofstream file(partial, std::ios::trunc);
        file << out.str();
        if (!file.flush()) {
            return core::Error{partial + ": write failed"};
        }
    }
    if (std::rename(partial.c_str(), path.c_str()) != 0) {
        return core::Error{path + ": cannot replace it"};
    }
    return true;
}

core::Result<std::optional<Checkpoint>> loadCheckpoint(const std::string& path) {
    if (!std::filesystem::exists(path)) {
        return std::optional<Checkpoint>();
    }
    const auto text = core::readInputFile(path, "the monitor's checkpoint");
    if (!text) {
        return core::Error{text.error()};
    }
    std::istringstream lines(text.value());
    std::string line;
    if (!std::getline(lines, line) || line != kFormat) {
        return core::Error{path + ": not a monitor checkpoint (its first line is not \"" + kFormat + "\")"};
    }
    Checkpoint c;
    for (int number = 2; std::getline(lines, line); ++number) {
        std::istringstream row(line);
        std::string key;
        row >> key;
        bool known = true;
        if (key == "run_id") {
            row >> c.runId;
        } else if (key == "boot_ns") {
            row >> c.bootNs;
        } else if (key == "restarts") {
            row >> c.restarts;
        } else if (key == "world_restarts") {
            row >> c.worldRestarts;
        } else if (key == "beacons_at_monitor") {
            row >> c.beaconsAtMonitor;
        } else if (key == "in_range_expected") {
            row >> c.inRangeExpected;
        } else if (key == "in_range_heard") {
            row >> c.inRangeHeard;
        } else if (key == "all_joined_seconds") {
            c.allJoinedSeconds.emplace();
            row >> *c.allJoinedSeconds;
        } else if (key == "convergence_tick") {
            c.convergenceTick.emplace();
            row >> *c.convergenceTick;
        } else if (key == "refused") {
            std::string fault;
            std::uint64_t count = 0;
            row >> fault >> count;
            known = false;
            for (int k = 0; k < dds::kSampleFaultKinds; ++k) {
                if (fault == dds::faultName(static_cast<dds::SampleFault>(k))) {
                    c.refusedAtMonitor[k] = count;
                    known = true;
                }
            }
        } else {
            known = false;
        }
        if (!known || !row || c.restarts < 0) {
            return core::Error{path + ":" + std::to_string(number) + ": not a checkpoint line: " + line};
        }
    }
    if (c.runId.empty()) {
        return core::Error{path + ": names no run_id"};
    }
    return std::optional<Checkpoint>(std::move(c));
}

}  // namespace swarm::monitor
