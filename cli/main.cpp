// swarm: the swarm-dvf command line. Parses arguments and hands over to swarm::cli.
#include <CLI/CLI.hpp>
#include <iostream>

#include "swarm/app/command_line.hpp"
#include "swarm/app/network_flags.hpp"
#include "swarm/app/run_scenario.hpp"
#include "swarm/bench/bench_commands.hpp"
#include "swarm/cli/commands.hpp"
#include "swarm/core/limits.hpp"
#include "swarm/launch/impair.hpp"
#include "swarm/launch/network_choice.hpp"
#include "swarm/launch/run_swarm.hpp"
#include "swarm/launch/security_kit.hpp"

int main(int argc, char** argv) {
    CLI::App app{"swarm-dvf: Dynamic Virtual Force coverage for robot swarms"};
    app.require_subcommand(1);

    swarm::cli::SimOptions sim;
    std::string mapPath;
    int agents = 0;
    std::uint64_t seed = 0;
    double rCov = 0;
    int maxTicks = 0;
    std::string outDir;
    CLI::App* simCmd =
        app.add_subcommand("sim", "Run a scenario in the single-process deterministic simulator");
    simCmd
        ->add_option("scenario", sim.scenario,
                     "Scenario file, or a built-in name (circle, star, paper/p01...)")
        ->required();
    auto* mapOpt = simCmd->add_option("--map", mapPath, "Map PGM, replacing the scenario's");
    auto* agentsOpt = simCmd->add_option("--agents", agents, "Number of robots")
                          ->check(CLI::Range(1, swarm::core::kMaxAgents));
    auto* seedOpt = simCmd->add_option("--seed", seed, "Random seed");
    auto* rCovOpt = simCmd->add_option("--r-cov", rCov, "Coverage radius, cells")->check(CLI::PositiveNumber);
    auto* ticksOpt = simCmd->add_option("--max-ticks", maxTicks, "Tick limit")
                         ->check(CLI::Range(1, swarm::core::kMaxTicks));
    auto* outOpt =
        simCmd->add_option("--out", outDir, "Write summary.json, final_positions.csv, metrics.csv here");
    swarm::app::addLinkFlags(*simCmd, sim.overrides.lossProbability, sim.overrides.latencyMs,
                             sim.overrides.jitterMs);
    swarm::app::addControllerFlag(*simCmd, sim.overrides.controller);

    swarm::launch::RunOptions run;
    run.network.qosFile = SWARM_DEFAULT_QOS_FILE;
    int runAgents = 0;
    std::uint64_t runSeed = 0;
    int runDomain = 0;
    std::string runOut;
    CLI::App* runCmd =
        app.add_subcommand("run", "Run a scenario as a distributed swarm: one process per robot over DDS");
    runCmd->add_option("scenario", run.scenario, "Scenario file, or a built-in name")->required();
    auto* runAgentsOpt = runCmd->add_option("--agents", runAgents, "Number of robot processes")
                             ->check(CLI::Range(1, swarm::launch::kMaxRunAgents));
    auto* runSeedOpt = runCmd->add_option("--seed", runSeed, "Random seed");
    auto* runDomainOpt = runCmd->add_option("--domain", runDomain, "DDS domain id (default: a free one)")
                             ->check(CLI::Range(0, swarm::dds::kMaxDomainId));
    auto* runOutOpt = runCmd->add_option("--out", runOut, "Run directory (default runs/NAME-TIME)");
    int runMaxTicks = 0;
    auto* runTicksOpt = runCmd->add_option("--max-ticks", runMaxTicks, "Tick limit")
                            ->check(CLI::Range(1, swarm::core::kMaxTicks));
    swarm::dds::Transport runTransport = swarm::dds::Transport::Shm;
    auto* transportOpt = runCmd
                             ->add_option("--transport", runTransport,
                                          "Data transport: shm or udp (default: shm under " +
                                              std::to_string(swarm::launch::kDiscoveryServerFromAgents) +
                                              " agents, else udp with a discovery server; udp with --netns)")
                             ->transform(CLI::CheckedTransformer(swarm::app::transportsByName()));
    swarm::app::addControllerFlag(*runCmd, run.overrides.controller);
    runCmd->add_flag("--discovery-server", run.discoveryServer,
                     "Start a Fast DDS Discovery Server (implies udp)");
    runCmd->add_option("--max-seconds", run.maxSeconds, "Give up after this long")
        ->check(CLI::PositiveNumber);
    runCmd
        ->add_option(
            "--join-timeout", run.joinTimeoutSeconds,
            "Give up when not every agent has joined after this many seconds (default 20 + 0.1 per agent)")
        ->check(CLI::Range(1.0, 3600.0));
    runCmd->add_flag("--quiet", run.quiet, "No progress lines");
    runCmd
        ->add_option("--web", run.webPort, "Live dashboard at http://127.0.0.1:PORT/ (served by the monitor)")
        ->check(CLI::Range(1, 65535));
    swarm::app::addLinkFlags(*runCmd, run.overrides.lossProbability, run.overrides.latencyMs,
                             run.overrides.jitterMs);
    auto* netnsFlag = runCmd->add_flag(
        "--netns", run.netns,
        "Each process in its own network namespace on a bridge, over UDP (needs root; docs/network.md)");
    for (CLI::Option* kernelFlag : swarm::app::addKernelImpairmentFlags(*runCmd, run.kernel)) {
        kernelFlag->needs(netnsFlag);
    }
    auto* secureFlag = runCmd->add_flag(
        "--secure", run.secure,
        "DDS Security: a CA for this run, a certificate per process, everything encrypted, each role's "
        "writes only (docs/security.md)");
    runCmd->add_flag("--keep-keys", run.keepKeys, "Keep the run's keys (in RUN_DIR/keys) after it")
        ->needs(secureFlag);

    swarm::bench::BenchPaperOptions bench;
    CLI::App* benchCmd = app.add_subcommand("bench", "Run benchmark suites");
    benchCmd->require_subcommand(1);
    CLI::App* paperCmd =
        benchCmd->add_subcommand("paper", "The paper's 20 benchmark problems (Tables 2 and 3)");
    paperCmd->add_option("--reps", bench.reps, "Repetitions per problem")->check(CLI::Range(1, 10000));
    paperCmd->add_option("--threads", bench.threads, "Worker threads (default: one per core)")
        ->check(CLI::Range(0, 256));
    paperCmd->add_option("--results", bench.resultsDir, "Where to write the tables (default: docs/results)");

    swarm::bench::BenchNoiseOptions noise;
    CLI::App* noiseCmd = benchCmd->add_subcommand(
        "noise", "Table 4's noise on problems 3, 5, 20 (the paper's Tables 5-7): simulated and distributed");
    noiseCmd->add_option("--reps", noise.reps, "Simulated runs per condition")->check(CLI::Range(1, 10000));
    noiseCmd
        ->add_option("--distributed-reps", noise.distributedReps,
                     "Distributed runs per condition, one process per robot (0: simulator only)")
        ->check(CLI::Range(0, 1000));
    noiseCmd->add_flag("--kernel", noise.kernel,
                       "Distributed beacon loss by the kernel between network namespaces (needs root)");
    noiseCmd->add_option("--threads", noise.threads, "Simulator threads (default: one per core)")
        ->check(CLI::Range(0, 256));
    noiseCmd->add_option("--results", noise.resultsDir, "Where to write the tables (default: docs/results)");
    noiseCmd->add_option("--runs", noise.runsDir, "Distributed run directories (default: runs/bench-noise)");
    noiseCmd->add_option("--problem", noise.problems, "Only these of problems 3, 5, 20 (repeatable)")
        ->check(CLI::IsMember({3, 5, 20}));

    swarm::bench::BenchLossOptions loss;
    swarm::bench::BenchBaselinesOptions baselines;
    CLI::App* baselinesCmd = benchCmd->add_subcommand(
        "baselines", "Table 8's problems with every controller (DVF and the paper's baselines)");
    baselinesCmd->add_option("--reps", baselines.reps, "Seeds per problem and controller")
        ->check(CLI::Range(1, 10000));
    baselinesCmd
        ->add_option(
            "--distributed-reps", baselines.distributedReps,
            "Also run each problem and controller this many times as real processes (0: simulator only)")
        ->check(CLI::Range(0, 1000));
    baselinesCmd->add_option("--threads", baselines.threads, "Worker threads (default: one per core)")
        ->check(CLI::Range(0, 256));
    baselinesCmd->add_option("--results", baselines.resultsDir,
                             "Where to write the tables (default: docs/results)");
    baselinesCmd->add_option("--runs", baselines.runsDir,
                             "Distributed run directories (default: runs/bench-baselines)");
    baselinesCmd
        ->add_option("--problem", baselines.problems, "Only these of problems 1, 2, 4, 5, 6, 19 (repeatable)")
        ->check(CLI::IsMember({1, 2, 4, 5, 6, 19}));
    CLI::App* lossCmd =
        benchCmd->add_subcommand("loss", "Coverage and convergence as beacon loss and latency grow");
    lossCmd->add_option("scenario", loss.scenario, "Scenario (default paper/p03)");
    lossCmd->add_option("--reps", loss.reps, "Seeds per condition")->check(CLI::Range(1, 10000));
    lossCmd->add_option("--threads", loss.threads, "Worker threads (default: one per core)")
        ->check(CLI::Range(0, 256));
    lossCmd->add_option("--results", loss.resultsDir, "Where to write the tables (default: docs/results)");

    swarm::cli::ReplayOptions replay;
    CLI::App* replayCmd = app.add_subcommand(
        "replay", "Draw a recorded run again (--png) or play it on the dashboard (--web PORT)");
    replayCmd->add_option("run_dir", replay.runDir, "A run directory (swarm sim --out, swarm run)")
        ->required();
    replayCmd->add_flag("--png", replay.png, "Write its snapshots and plots again");
    replayCmd->add_option("--out", replay.outDir, "Where --png writes (default: the run directory)");
    replayCmd->add_option("--web", replay.webPort, "Play it on the dashboard at http://127.0.0.1:PORT/")
        ->check(CLI::Range(1, 65535));
    replayCmd->add_option("--speed", replay.speed, "Times the recorded tick rate (default 1)")
        ->check(CLI::PositiveNumber);
    replayCmd
        ->add_option("--hold-seconds", replay.holdSeconds, "How long the last frame stays up (default 3600)")
        ->check(CLI::NonNegativeNumber);

    swarm::launch::KeysOptions keys;
    CLI::App* keysCmd = app.add_subcommand(
        "keys",
        "Make DDS Security keys for a run whose processes swarm run does not start (docker/compose.yml)");
    keysCmd->add_option("dir", keys.dir, "The folder to make (mode 0700)")->required();
    keysCmd->add_option("--domain", keys.domain, "The run's DDS domain id (default 0)")
        ->check(CLI::Range(0, swarm::dds::kMaxDomainId));
    keysCmd
        ->add_option("--agents", keys.agents,
                     "Also make agent-0 .. agent-(N-1), for agents started with --id")
        ->check(CLI::Range(0, swarm::launch::kMaxRunAgents));

    swarm::launch::ImpairOptions impair;
    CLI::App* impairCmd = app.add_subcommand(
        "impair",
        "Run a command while the kernel drops and delays UDP from the other agents (root, NET_ADMIN)");
    swarm::app::addKernelImpairmentFlags(*impairCmd, impair.impairment);
    impairCmd->add_option("--from", impair.agentSubnet, "The other agents' subnet, e.g. 172.28.128.0/17")
        ->required();
    impairCmd->add_option("--seed", impair.seed, "Random seed of the delays");
    impairCmd->add_option("command", impair.command, "The command to run, after --");

    if (const auto end = swarm::app::parseCommandLine(app, argc, argv)) {
        return *end;
    }
    if (simCmd->parsed()) {
        if (*mapOpt)
            sim.overrides.mapPath = mapPath;
        if (*agentsOpt)
            sim.overrides.agents = agents;
        if (*seedOpt)
            sim.overrides.seed = seed;
        if (*rCovOpt)
            sim.overrides.rCovCells = rCov;
        if (*ticksOpt)
            sim.overrides.maxTicks = maxTicks;
        if (*outOpt)
            sim.outDir = outDir;
        return swarm::cli::runSim(sim);
    }
    if (runCmd->parsed()) {
        if (*runAgentsOpt)
            run.overrides.agents = runAgents;
        if (*runSeedOpt)
            run.overrides.seed = runSeed;
        if (*runDomainOpt)
            run.domain = runDomain;
        if (*runOutOpt)
            run.outDir = runOut;
        if (*runTicksOpt)
            run.overrides.maxTicks = runMaxTicks;
        if (*transportOpt)
            run.transport = runTransport;
        if (run.netns && run.transport == swarm::dds::Transport::Shm) {
            std::cerr << "--netns needs --transport udp: shared memory would bypass the kernel's network\n";
            return swarm::app::kExitBadInput;
        }
        return swarm::launch::runSwarm(run);
    }
    if (replayCmd->parsed()) {
        return swarm::cli::runReplay(replay);
    }
    if (keysCmd->parsed()) {
        return swarm::launch::runKeys(keys);
    }
    if (impairCmd->parsed()) {
        return swarm::launch::runImpair(impair);
    }
    if (noiseCmd->parsed()) {
        return swarm::bench::runBenchNoise(noise);
    }
    if (baselinesCmd->parsed()) {
        return swarm::bench::runBenchBaselines(baselines);
    }
    if (lossCmd->parsed()) {
        return swarm::bench::runBenchLoss(loss);
    }
    return swarm::bench::runBenchPaper(bench);
}
