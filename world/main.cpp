// swarm-world: the world process of a distributed swarm run (normally started by `swarm run`).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <filesystem>

#include "swarm/app/command_line.hpp"
#include "swarm/app/exit_code.hpp"
#include "swarm/app/impairment_flags.hpp"
#include "swarm/app/process.hpp"
#include "swarm/core/limits.hpp"
#include "swarm/dds_process/network_flags.hpp"
#include "swarm/world/world_app.hpp"

int main(int argc, char** argv) {
    CLI::App cli{"swarm-world: owns the area, the run clock and the agents' ids"};
    swarm::world::WorldOptions options;
    swarm::app::addNetworkFlags(cli, options.network);
    cli.add_option("scenario", options.scenarioPath, "Scenario file")->required();
    int agents = 0;
    std::uint64_t seed = 0;
    auto* agentsOpt =
        cli.add_option("--agents", agents, "Number of robots")->check(CLI::Range(1, swarm::core::kMaxAgents));
    auto* seedOpt = cli.add_option("--seed", seed, "Random seed")->check(swarm::app::wholeNumber());
    int maxTicks = 0;
    auto* ticksOpt =
        cli.add_option("--max-ticks", maxTicks, "Tick limit")->check(CLI::Range(1, swarm::core::kMaxTicks));
    cli.add_option("--join-timeout", options.joinTimeoutSeconds,
                   "Seconds to wait for every agent before giving up (default 20 + 0.1 per agent)")
        ->check(swarm::app::numberFromTo(1, 3600));
    double joinSettle = 0;
    auto* joinSettleOpt =
        cli.add_option("--join-settle", joinSettle,
                       "Run with as many agents as join: start when none has joined for this many seconds")
            ->check(swarm::app::positiveNumber())
            ->excludes(agentsOpt);
    cli.add_flag("--await-monitor", options.awaitMonitor,
                 "Tick 0 also waits until the monitor hears every robot (not with --join-settle)")
        ->excludes(joinSettleOpt);
    double startDelay = 0;
    auto* startDelayOpt =
        cli.add_option("--start-delay", startDelay,
                       "Seconds between the last join and tick 0 (default 1 + 0.05 per agent)")
            ->check(swarm::app::nonNegativeNumber());
    cli.add_option("--max-seconds", options.maxSeconds, "Exit after this long whatever happens")
        ->check(swarm::app::positiveNumber());
    auto* stateOpt =
        cli.add_option("--state", options.statePath,
                       "File that lets a world started again with these arguments resume the run "
                       "(default /tmp/swarm-dvf-state/world-dDOMAIN.state)");
    swarm::app::addLinkFlags(cli, options.overrides.lossProbability, options.overrides.latencyMs,
                             options.overrides.jitterMs);
    swarm::app::addControllerFlag(cli, options.overrides.controller);
    if (const auto end = swarm::app::parseCommandLine(cli, argc, argv)) {
        return *end;
    }
    if (*agentsOpt)
        options.overrides.agents = agents;
    if (*seedOpt)
        options.overrides.seed = seed;
    if (*ticksOpt)
        options.overrides.maxTicks = maxTicks;
    if (*startDelayOpt)
        options.startDelaySeconds = startDelay;
    if (*joinSettleOpt)
        options.joinSettleSeconds = joinSettle;
    if (!*stateOpt) {
        options.statePath = (std::filesystem::temp_directory_path() / "swarm-dvf-state" /
                             ("world-d" + std::to_string(options.network.domain) + ".state"))
                                .string();
    }
    if (auto valid = swarm::dds::validate(options.network); !valid) {
        spdlog::error("{}", valid.error());
        return swarm::app::kExitBadInput;
    }
    swarm::app::installStopHandlers();
    swarm::world::WorldApp app(options);
    return app.run();
}
