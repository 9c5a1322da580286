// swarm: the swarm-dvf command line. Parses arguments and hands over to swarm::cli.
#include <CLI/CLI.hpp>
#include <iostream>

#include "swarm/cli/commands.hpp"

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
    auto* agentsOpt =
        simCmd->add_option("--agents", agents, "Number of robots")->check(CLI::Range(1, 100000));
    auto* seedOpt = simCmd->add_option("--seed", seed, "Random seed");
    auto* rCovOpt = simCmd->add_option("--r-cov", rCov, "Coverage radius, cells")->check(CLI::PositiveNumber);
    auto* ticksOpt =
        simCmd->add_option("--max-ticks", maxTicks, "Tick limit")->check(CLI::Range(1, 10000000));
    auto* outOpt =
        simCmd->add_option("--out", outDir, "Write summary.json, final_positions.csv, metrics.csv here");

    swarm::cli::BenchPaperOptions bench;
    CLI::App* benchCmd = app.add_subcommand("bench", "Run benchmark suites");
    benchCmd->require_subcommand(1);
    CLI::App* paperCmd =
        benchCmd->add_subcommand("paper", "The paper's 20 benchmark problems (Tables 2, 3, 5-7)");
    paperCmd->add_option("--reps", bench.reps, "Repetitions per problem")->check(CLI::Range(1, 10000));
    paperCmd->add_flag("--noise", bench.noise,
                       "Also run the Table 5-7 noise conditions for problems 3, 5, 20");
    paperCmd->add_option("--threads", bench.threads, "Worker threads (default: one per core)")
        ->check(CLI::Range(0, 256));
    paperCmd->add_option("--results", bench.resultsDir, "Where to write the tables (default: docs/results)");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? swarm::cli::kExitOk : swarm::cli::kExitBadInput;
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
    return swarm::cli::runBenchPaper(bench);
}
