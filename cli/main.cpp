// swarm: the swarm-dvf command line. Each subcommand's flags fill its options; main hands them to the
// subcommand (cli/, launch/, bench/).
#include <CLI/CLI.hpp>

#include "swarm/app/command_line.hpp"
#include "swarm/app/impairment_flags.hpp"
#include "swarm/bench/bench_commands.hpp"
#include "swarm/cli/commands.hpp"
#include "swarm/core/limits.hpp"
#include "swarm/dds_process/network_flags.hpp"
#include "swarm/launch/impair.hpp"
#include "swarm/launch/mailboxes.hpp"
#include "swarm/launch/network_choice.hpp"
#include "swarm/launch/run_swarm.hpp"
#include "swarm/launch/security_kit.hpp"

namespace {

using swarm::app::addControllerFlag;
using swarm::app::addLinkFlags;

/// Robots, seed, tick limit, link model and controller: the scenario overrides `sim` and `run` share.
void addOverrideFlags(CLI::App& command, swarm::config::Overrides& overrides, int mostAgents,
                      const std::string& agentsHelp) {
    command.add_option("--agents", overrides.agents, agentsHelp)->check(CLI::Range(1, mostAgents));
    command.add_option("--seed", overrides.seed, "Random seed")->check(swarm::app::wholeNumber());
    command.add_option("--max-ticks", overrides.maxTicks, "Tick limit")
        ->check(CLI::Range(1, swarm::core::kMaxTicks));
    addLinkFlags(command, overrides.lossProbability, overrides.latencyMs, overrides.jitterMs);
    addControllerFlag(command, overrides.controller);
}

CLI::App* addSim(CLI::App& app, swarm::cli::SimOptions& sim) {
    CLI::App* cmd = app.add_subcommand("sim", "Run a scenario in the single-process deterministic simulator");
    cmd->add_option("scenario", sim.scenario,
                    "Scenario file, or a built-in name (circle, star, paper/p01...)")
        ->required();
    cmd->add_option("--map", sim.overrides.mapPath, "Map PGM, replacing the scenario's");
    addOverrideFlags(*cmd, sim.overrides, swarm::core::kMaxAgents, "Number of robots");
    cmd->add_option("--r-cov", sim.overrides.rCovCells, "Coverage radius, cells")
        ->check(swarm::app::positiveNumber());
    cmd->add_option(
        "--out", sim.outDir,
        "Write the run directory here: summary.json, final_positions.csv, metrics.csv, positions.bin, "
        "areas/ and the pictures (docs/records.md)");
    cmd->add_option("--sample-every", sim.sampleEveryTicks,
                    "With --out: record metrics and positions every K ticks (default: 1 under 2,000 robots, "
                    "then robots / 1000, at most 10); the last tick always")
        ->check(CLI::Range(1, swarm::core::kMaxTicks));
    cmd->add_option("--threads", sim.threads,
                    "Threads for the robots and the metrics (default: one per core)")
        ->check(CLI::Range(0, 256));
    return cmd;
}

CLI::App* addRun(CLI::App& app, swarm::launch::RunOptions& run) {
    CLI::App* cmd =
        app.add_subcommand("run", "Run a scenario as a distributed swarm: one process per robot over DDS");
    cmd->add_option("scenario", run.scenario, "Scenario file, or a built-in name")->required();
    addOverrideFlags(*cmd, run.overrides, swarm::core::kMaxAgents,
                     "Number of robots (at most " + std::to_string(swarm::launch::kMaxRunAgents) +
                         " agent processes: see --robots-per-process)");
    cmd->add_option("--domain", run.domain, "DDS domain id (default: a free one)")
        ->check(CLI::Range(0, swarm::dds::kMaxDomainId));
    cmd->add_option("--out", run.outDir, "Run directory (default runs/NAME-TIME)");
    cmd->add_option("--transport", run.transport,
                    "Data transport: shm or udp (default: shm under " +
                        std::to_string(swarm::launch::kDiscoveryServerFromAgents) +
                        " agents, else udp with a discovery server; udp with --netns)")
        ->transform(swarm::app::transportByName());
    cmd->add_flag("--discovery-server", run.discoveryServer,
                  "Start a Fast DDS Discovery Server (implies udp)");
    cmd->add_flag("--mailboxes", run.mailboxes,
                  "UDP, with each agent's user data in a shared-memory mailbox it empties once a tick "
                  "(implies udp; not with --netns; docs/dds.md)");
    cmd->add_option("--max-seconds", run.maxSeconds, "Give up after this long")
        ->check(swarm::app::positiveNumber());
    cmd->add_option(
           "--join-timeout", run.joinTimeoutSeconds,
           "Give up when not every agent has joined after this many seconds (default 20 + 0.1 per agent)")
        ->check(swarm::app::numberFromTo(1, 3600));
    cmd->add_flag("--quiet", run.quiet, "No progress lines");
    cmd->add_option("--web", run.webPort, "Live dashboard at http://127.0.0.1:PORT/ (served by the monitor)")
        ->check(CLI::Range(1, 65535));
    auto* netns = cmd->add_flag(
        "--netns", run.netns,
        "Each process in its own network namespace on a bridge, over UDP (needs root; docs/network.md)");
    for (CLI::Option* kernelFlag : swarm::app::addKernelImpairmentFlags(*cmd, run.kernel)) {
        kernelFlag->needs(netns);
    }
    auto* secure = cmd->add_flag("--secure", run.secure,
                                 "DDS Security: a CA for this run, a certificate per process, everything "
                                 "encrypted, each role's writes only (docs/security.md)");
    cmd->add_flag("--keep-keys", run.keepKeys, "Keep the run's keys (in RUN_DIR/keys) after it")
        ->needs(secure);
    cmd->add_option("--robots-per-process", run.robotsPerProcess,
                    "K robots in each agent process, grouped by where they start (default 1: one process "
                    "per robot; docs/design-shared-processes.md)")
        ->check(CLI::Range(1, 1000));
    return cmd;
}

/// --reps, --threads and --results, which every bench has.
void addBenchFlags(CLI::App& bench, int& reps, const char* repsHelp, int& threads, std::string& resultsDir) {
    bench.add_option("--reps", reps, repsHelp)->check(CLI::Range(1, 10000));
    bench.add_option("--threads", threads, "Worker threads (default: one per core)")
        ->check(CLI::Range(0, 256));
    bench.add_option("--results", resultsDir, "Where to write the tables (default: docs/results)");
}

struct BenchCommands {
    swarm::bench::BenchPaperOptions paper;
    swarm::bench::BenchNoiseOptions noise;
    swarm::bench::BenchBaselinesOptions baselines;
    swarm::bench::BenchLossOptions loss;
    CLI::App* noiseCmd = nullptr;
    CLI::App* baselinesCmd = nullptr;
    CLI::App* lossCmd = nullptr;
};

CLI::App* addBench(CLI::App& app, BenchCommands& b) {
    CLI::App* cmd = app.add_subcommand("bench", "Run benchmark suites");
    cmd->require_subcommand(1);
    CLI::App* paper = cmd->add_subcommand("paper", "The paper's 20 benchmark problems (Tables 2 and 3)");
    addBenchFlags(*paper, b.paper.reps, "Repetitions per problem", b.paper.threads, b.paper.resultsDir);

    b.noiseCmd = cmd->add_subcommand(
        "noise", "Table 4's noise on problems 3, 5, 20 (the paper's Tables 5-7): simulated and distributed");
    addBenchFlags(*b.noiseCmd, b.noise.reps, "Simulated runs per condition", b.noise.threads,
                  b.noise.resultsDir);
    b.noiseCmd
        ->add_option("--distributed-reps", b.noise.distributedReps,
                     "Distributed runs per condition, one process per robot (0: simulator only)")
        ->check(CLI::Range(0, 1000));
    b.noiseCmd->add_flag("--kernel", b.noise.kernel,
                         "Distributed beacon loss by the kernel between network namespaces (needs root)");
    b.noiseCmd->add_option("--runs", b.noise.runsDir,
                           "Distributed run directories (default: runs/bench-noise)");
    b.noiseCmd->add_option("--problem", b.noise.problems, "Only these of problems 3, 5, 20 (repeatable)")
        ->check(CLI::IsMember({3, 5, 20}));

    b.baselinesCmd = cmd->add_subcommand(
        "baselines", "Table 8's problems with every controller (DVF and the paper's baselines)");
    addBenchFlags(*b.baselinesCmd, b.baselines.reps, "Seeds per problem and controller", b.baselines.threads,
                  b.baselines.resultsDir);
    b.baselinesCmd
        ->add_option(
            "--distributed-reps", b.baselines.distributedReps,
            "Also run each problem and controller this many times as real processes (0: simulator only)")
        ->check(CLI::Range(0, 1000));
    b.baselinesCmd->add_option("--runs", b.baselines.runsDir,
                               "Distributed run directories (default: runs/bench-baselines)");
    b.baselinesCmd
        ->add_option("--problem", b.baselines.problems,
                     "Only these of problems 1, 2, 4, 5, 6, 19 (repeatable)")
        ->check(CLI::IsMember({1, 2, 4, 5, 6, 19}));

    b.lossCmd = cmd->add_subcommand("loss", "Coverage and convergence as beacon loss and latency grow");
    b.lossCmd->add_option("scenario", b.loss.scenario, "Scenario (default paper/p03)");
    addBenchFlags(*b.lossCmd, b.loss.reps, "Seeds per condition", b.loss.threads, b.loss.resultsDir);
    return cmd;
}

int runBench(const BenchCommands& b) {
    if (b.noiseCmd->parsed()) {
        return swarm::bench::runBenchNoise(b.noise);
    }
    if (b.baselinesCmd->parsed()) {
        return swarm::bench::runBenchBaselines(b.baselines);
    }
    if (b.lossCmd->parsed()) {
        return swarm::bench::runBenchLoss(b.loss);
    }
    return swarm::bench::runBenchPaper(b.paper);
}

CLI::App* addReplay(CLI::App& app, swarm::cli::ReplayOptions& replay) {
    CLI::App* cmd = app.add_subcommand(
        "replay", "Draw a recorded run again (--png) or play it on the dashboard (--web PORT)");
    cmd->add_option("run_dir", replay.runDir, "A run directory (swarm sim --out, swarm run)")->required();
    cmd->add_flag("--png", replay.png, "Write its snapshots and plots again");
    cmd->add_option("--out", replay.outDir, "Where --png writes (default: the run directory)");
    cmd->add_option("--web", replay.webPort, "Play it on the dashboard at http://127.0.0.1:PORT/")
        ->check(CLI::Range(1, 65535));
    cmd->add_option("--speed", replay.speed, "Times the recorded tick rate (default 1)")
        ->check(swarm::app::positiveNumber());
    cmd->add_option("--hold-seconds", replay.holdSeconds, "How long the last frame stays up (default 3600)")
        ->check(swarm::app::nonNegativeNumber());
    return cmd;
}

CLI::App* addKeys(CLI::App& app, swarm::launch::KeysOptions& keys) {
    CLI::App* cmd = app.add_subcommand(
        "keys",
        "Make DDS Security keys for a run whose processes swarm run does not start (docker/compose.yml)");
    cmd->add_option("dir", keys.dir, "The folder to make (mode 0700)")->required();
    cmd->add_option("--domain", keys.domain, "The run's DDS domain id (default 0)")
        ->check(CLI::Range(0, swarm::dds::kMaxDomainId));
    cmd->add_option("--agents", keys.agents, "Also make agent-0 .. agent-(N-1), for agents started with --id")
        ->check(CLI::Range(0, swarm::launch::kMaxRunAgents));
    return cmd;
}

CLI::App* addImpair(CLI::App& app, swarm::launch::ImpairOptions& impair) {
    CLI::App* cmd = app.add_subcommand(
        "impair",
        "Run a command while the kernel drops and delays UDP from the other agents (root, NET_ADMIN)");
    swarm::app::addKernelImpairmentFlags(*cmd, impair.impairment);
    // Exactly one way of telling which packets are the other agents'.
    CLI::Option_group* source = cmd->add_option_group("source", "Which packets are the other agents'");
    source->add_option("--from", impair.from.subnet, "The other agents' subnet, e.g. 172.28.128.0/17")
        ->check(
            [](const std::string& v) { return v.empty() ? std::string("give a subnet") : std::string(); });
    source->add_flag("--from-marked")
        ->description(
            "Tell the other agents' packets by the DSCP mark every agent host sets (this one too): for "
            "orchestrators that hand out the addresses (docs/orchestrators.md)");
    source->require_option(1);
    cmd->add_option("--seed", impair.seed, "Random seed of the delays")->check(swarm::app::wholeNumber());
    cmd->add_option("command", impair.command, "The command to run, after --");
    return cmd;
}

CLI::App* addMailboxes(CLI::App& app) {
    return app.add_subcommand(
        "mailboxes", "List this host's agent mailboxes (swarm run --mailboxes) and what each carried");
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"swarm-dvf: Dynamic Virtual Force coverage for robot swarms"};
    app.require_subcommand(1);
    swarm::cli::SimOptions sim;
    swarm::launch::RunOptions run;
    run.network.qosFile = SWARM_DEFAULT_QOS_FILE;
    BenchCommands bench;
    swarm::cli::ReplayOptions replay;
    swarm::launch::KeysOptions keys;
    swarm::launch::ImpairOptions impair;
    CLI::App* simCmd = addSim(app, sim);
    CLI::App* runCmd = addRun(app, run);
    addBench(app, bench);
    CLI::App* replayCmd = addReplay(app, replay);
    CLI::App* keysCmd = addKeys(app, keys);
    CLI::App* impairCmd = addImpair(app, impair);
    CLI::App* mailboxesCmd = addMailboxes(app);
    if (const auto end = swarm::app::parseCommandLine(app, argc, argv)) {
        return *end;
    }
    if (simCmd->parsed()) {
        return swarm::cli::runSim(sim);
    }
    if (runCmd->parsed()) {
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
    if (mailboxesCmd->parsed()) {
        return swarm::launch::runMailboxes();
    }
    return runBench(bench);
}
