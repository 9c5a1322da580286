#pragma once
/// The `swarm` subcommands that live in the command line itself (`run`, `impair` and `keys` are in
/// launch/, `bench` in bench/). Each returns the exit code (app::ExitCode).

#include <optional>
#include <string>

#include "swarm/config/scenario.hpp"

namespace swarm::cli {

struct SimOptions {
    std::string scenario;
    config::Overrides overrides;
    std::optional<std::string> outDir;
    std::optional<int> sampleEveryTicks;  ///< default: sim::defaultSampleEveryTicks(robots)
    int threads = 0;                      ///< 0: one per core
};
/// `swarm sim`: the scenario in the simulator, in this process.
int runSim(const SimOptions& options);

struct ReplayOptions {
    std::string runDir;
    bool png = false;                   ///< draw the run directory's pictures again
    std::optional<std::string> outDir;  ///< where the pictures go (default: the run directory)
    std::optional<int> webPort;         ///< play the run on the dashboard
    std::string webAddress = "127.0.0.1";
    double speed = 1.0;         ///< times the recorded tick rate
    double holdSeconds = 3600;  ///< how long the last frame stays up
};
/// `swarm replay RUN_DIR`: a recorded run as pictures (--png) or on the dashboard (--web PORT).
int runReplay(const ReplayOptions& options);

}  // namespace swarm::cli
