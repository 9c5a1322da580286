// `swarm bench noise`: the paper's Table 4 conditions on problems 3, 5 and 20 (its Tables 5-7), in the
// simulator and as distributed runs, beside the paper's numbers. docs/results/noise.* are written by
// this command only.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

#include "swarm/app/console.hpp"
#include "swarm/app/exit_code.hpp"
#include "swarm/bench/bench_commands.hpp"
#include "swarm/bench/bench_runner.hpp"
#include "swarm/bench/paper_reference.hpp"
#include "swarm/core/parallel.hpp"
#include "swarm/netlab/netns_lab.hpp"
#include "swarm/record/run_record.hpp"

namespace swarm::bench {
namespace {

namespace fs = std::filesystem;

std::string commandLine(const BenchNoiseOptions& o) {
    std::string line = "swarm bench noise --reps " + std::to_string(o.reps) + " --distributed-reps " +
                       std::to_string(o.distributedReps) + (o.kernel ? " --kernel" : "");
    if (o.problems.size() != kNoiseProblems.size()) {
        for (const int p : o.problems) {
            line += " --problem " + std::to_string(p);
        }
    }
    return line;
}

/// The condition as scenario settings; with `lossInKernel` the beacon loss is left to the kernel.
config::NoiseEdit editFor(const NoiseCondition& c, bool lossInKernel) {
    return {c.rangeNoiseFactor, lossInKernel ? 0.0 : c.dropProbability, c.actuatorDelayMs};
}

/// One distributed run of `scenarioText` with `seed`; its figures, or nothing when the run failed.
std::optional<Outcome> runDistributedOnce(const std::string& scenarioText, std::uint64_t seed,
                                          double kernelLoss, bool kernel, const fs::path& dir) {
    fs::create_directories(dir);
    const fs::path scenario = dir / "scenario.textproto";
    std::ofstream(scenario) << scenarioText;
    launch::RunOptions run;
    run.scenario = scenario.string();
    run.overrides.seed = seed;
    run.maxSeconds = 600;
    if (kernel) {
        run.netns = true;
        run.kernel.lossProbability = kernelLoss;
    }
    return distributedOutcome(run, dir);
}

/// One scenario text per (problem, condition) of the problems asked for: the simulator and the distributed
/// runs use the same.
struct NoiseGrid {
    std::vector<std::size_t> tables;  ///< the tables asked for, as indices into kNoiseProblems
    std::vector<std::string> texts;   ///< table-major, then condition
    std::vector<config::ScenarioSpec> specs;
};

core::Result<NoiseGrid> noiseGrid(const BenchNoiseOptions& options) {
    NoiseGrid grid;
    for (std::size_t t = 0; t < kNoiseProblems.size(); ++t) {
        if (std::find(options.problems.begin(), options.problems.end(), kNoiseProblems[t]) !=
            options.problems.end()) {
            grid.tables.push_back(t);
        }
    }
    for (const std::size_t t : grid.tables) {
        const std::string path = paperProblemPath(kNoiseProblems[t]);
        for (const NoiseCondition& condition : kNoiseConditions) {
            auto text = config::scenarioTextWithNoise(path, editFor(condition, false));
            if (!text) {
                return core::Error{text.error()};
            }
            auto spec = config::parseScenario(text.value(), path);
            if (!spec) {
                return core::Error{spec.error()};
            }
            grid.texts.push_back(std::move(text).value());
            grid.specs.push_back(std::move(spec).value());
        }
    }
    return grid;
}

/// One run at a time (each is one process per robot), seeds 1..distributedReps, per condition; counts the
/// runs that failed.
std::vector<std::vector<Outcome>> runDistributedGrid(const BenchNoiseOptions& options, const NoiseGrid& grid,
                                                     app::ProgressLine& progress, int& failedRuns) {
    const auto started = std::chrono::steady_clock::now();
    const std::size_t conditions = kNoiseConditions.size();
    std::vector<std::vector<Outcome>> distributed(grid.specs.size());
    const fs::path root =
        fs::absolute(options.runsDir.empty() ? fs::path("runs") / "bench-noise" : fs::path(options.runsDir));
    const std::size_t total = grid.specs.size() * static_cast<std::size_t>(options.distributedReps);
    app::tell("swarm bench noise: " + std::to_string(total) + " distributed runs (" +
              (options.kernel ? "loss by the kernel between network namespaces"
                              : "loss at each agent's DDS receive path") +
              "), one at a time, run directories under " + root.string());
    std::size_t done = 0;
    for (std::size_t k = 0; k < grid.specs.size(); ++k) {
        const NoiseCondition& condition = kNoiseConditions[k % conditions];
        const int problem = kNoiseProblems[grid.tables[k / conditions]];
        // With --kernel the loss moves from the link model into the kernel.
        const std::string text =
            options.kernel
                ? config::scenarioTextWithNoise(paperProblemPath(problem), editFor(condition, true)).value()
                : grid.texts[k];
        for (int r = 1; r <= options.distributedReps; ++r) {
            char name[64];
            std::snprintf(name, sizeof name, "p%02d-c%02zu-seed%d", problem, k % conditions, r);
            progress.finish();  // swarm run prints its own lines
            const auto outcome = runDistributedOnce(text, static_cast<std::uint64_t>(r),
                                                    condition.dropProbability, options.kernel, root / name);
            ++done;
            const double elapsed =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
            char line[256];
            std::snprintf(line, sizeof line, "  [%zu/%zu] No. %d, %s, seed %d: %s  (%.0f s elapsed)", done,
                          total, problem, std::string(condition.label).c_str(), r,
                          outcome ? fmt("coverage %.2f %%", 100.0 * outcome->coverage).c_str() : "FAILED",
                          elapsed);
            progress.print(line);
            progress.update(static_cast<double>(done), static_cast<double>(total), "distributed runs");
            if (outcome) {
                distributed[k].push_back(*outcome);
            } else {
                ++failedRuns;
            }
        }
    }
    return distributed;
}

/// noise.md and noise.csv: per problem and condition, simulated and distributed beside the paper.
void writeNoiseTables(const BenchNoiseOptions& options, const NoiseGrid& grid,
                      const std::vector<std::vector<Outcome>>& simulated,
                      const std::vector<std::vector<Outcome>>& distributed, std::ostringstream& md,
                      std::ostringstream& csv) {
    const std::size_t conditions = kNoiseConditions.size();
    const std::vector<std::size_t>& tables = grid.tables;
    const std::vector<config::ScenarioSpec>& specs = grid.specs;
    const config::ScenarioSpec& first = specs.front();
    md << "# Tables 5-7 analog: DVF under the paper's Table 4 noise\n\n"
       << "Generated by `" << commandLine(options) << "`: " << options.reps
       << " simulated runs per condition (seeds 1.." << options.reps << ")";
    if (options.distributedReps > 0) {
        md << " and " << options.distributedReps << " distributed runs (seeds 1.." << options.distributedReps
           << ", one process per robot over Fast DDS, "
           << (options.kernel ? "beacon loss by the kernel between network namespaces"
                              : "beacon loss at each agent's DDS receive path")
           << ")";
    }
    md << ". Distance noise: range error sigma = a * d_max; communication noise: each beacon lost on its "
          "link with the given probability (the last heard position is used for up to "
       << first.noise.staleTicks << " ticks); actuator delay at " << first.tickMs
       << " ms per tick. Coverage in percent; \"dist.\" columns are the distributed runs. Do not edit: run "
          "the command again.\n\n";
    csv << "problem,condition,mode,runs,coverage_mean,coverage_std,entropy_mean,entropy_normalized_mean,"
           "distance_mean,converged_runs,paper_coverage,paper_uniformity,paper_distance\n";
    for (std::size_t row = 0; row < tables.size(); ++row) {
        const std::size_t t = tables[row];
        md << "## No. " << kNoiseProblems[t] << " (Table " << 5 + t << ")\n\n"
           << "| Condition | Coverage | Std | Dist. coverage | Paper coverage | H/ln n | Paper uniformity | "
              "Distance | Dist. distance | Paper distance | Converged | Dist. converged |\n"
           << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
        for (std::size_t k = 0; k < conditions; ++k) {
            const std::size_t index = row * conditions + k;
            const Column sim = summarise(simulated[index]);
            const PaperNoiseCell& paper = kPaperNoiseTables[t][k];
            const bool haveDistributed = !distributed[index].empty();
            const Column dist = haveDistributed ? summarise(distributed[index]) : Column{};
            const std::string none = options.distributedReps > 0 ? "failed" : "-";
            md << "| " << kNoiseConditions[k].label << " | " << fmt("%.2f %%", sim.coverage.mean) << " | "
               << fmt("%.1f %%", sim.coverage.sd) << " | "
               << (haveDistributed ? fmt("%.2f %%", dist.coverage.mean) : none) << " | "
               << fmt("%.2f %%", paper.coveragePercent) << " | " << fmt("%.3f", sim.entropyNormalized.mean)
               << " | " << fmt("%.2f", paper.uniformity) << " | " << fmt("%.1f", sim.distance.mean) << " | "
               << (haveDistributed ? fmt("%.1f", dist.distance.mean) : none) << " | "
               << fmt("%.1f", paper.distance) << " | " << sim.converged << "/" << options.reps << " | "
               << (haveDistributed
                       ? std::to_string(dist.converged) + "/" + std::to_string(options.distributedReps)
                       : none)
               << " |\n";
            const auto csvRow = [&](const char* mode, const Column& c, std::size_t runs) {
                csv << kNoiseProblems[t] << ",\"" << kNoiseConditions[k].label << "\"," << mode << ',' << runs
                    << ',' << fmt("%.4f,%.4f,%.4f", c.coverage.mean, c.coverage.sd, c.entropy.mean) << ','
                    << fmt("%.4f,%.3f", c.entropyNormalized.mean, c.distance.mean) << ',' << c.converged
                    << ',' << fmt("%.2f,%.2f,%.2f", paper.coveragePercent, paper.uniformity, paper.distance)
                    << '\n';
            };
            csvRow("sim", sim, static_cast<std::size_t>(options.reps));
            if (haveDistributed) {
                csvRow(options.kernel ? "distributed-kernel" : "distributed", dist,
                       distributed[index].size());
            }
        }
        md << "\n";
    }
}

/// One plot per problem: coverage per condition, simulated (with CI), distributed, and the paper's.
bool writeNoisePlots(const BenchNoiseOptions& options, const NoiseGrid& grid,
                     const std::vector<std::vector<Outcome>>& simulated,
                     const std::vector<std::vector<Outcome>>& distributed, const fs::path& results) {
    const std::size_t conditions = kNoiseConditions.size();
    const std::vector<std::size_t>& tables = grid.tables;
    for (std::size_t row = 0; row < tables.size(); ++row) {
        const std::size_t t = tables[row];
        std::vector<double> x;
        std::vector<Column> columns;
        std::vector<std::string> labels;
        render::Series dist{
            "distributed (" + std::to_string(options.distributedReps) + " seeds)", {}, {}, {}, {}, true};
        render::Series paper{"paper (Table " + std::to_string(5 + t) + ")", {}, {}, {}, {}, true};
        for (std::size_t k = 0; k < conditions; ++k) {
            const std::size_t index = row * conditions + k;
            x.push_back(static_cast<double>(k));
            columns.push_back(summarise(simulated[index]));
            labels.emplace_back(kNoiseConditions[k].label);
            paper.x.push_back(static_cast<double>(k));
            paper.y.push_back(kPaperNoiseTables[t][k].coveragePercent);
            if (!distributed[index].empty()) {
                dist.x.push_back(static_cast<double>(k));
                dist.y.push_back(summarise(distributed[index]).coverage.mean);
            }
        }
        std::vector<render::Series> series = {
            coverageSeries("swarm sim (" + std::to_string(options.reps) + " seeds, 95 % CI)", x, columns),
            paper};
        if (!dist.x.empty()) {
            series.push_back(dist);
        }
        const render::Plot plot{"No. " + std::to_string(kNoiseProblems[t]) + " under Table 4's noise",
                                "",
                                "coverage (%)",
                                series,
                                std::nullopt,
                                100.0,
                                labels};
        if (!writePlot(plot, results / ("noise_p" + std::to_string(kNoiseProblems[t]) + ".png"))) {
            return false;
        }
    }
    return true;
}

}  // namespace

int runBenchNoise(const BenchNoiseOptions& options) {
    if (options.kernel && options.distributedReps > 0) {
        if (const std::string why = netlab::NetnsLab::unavailableReason(); !why.empty()) {
            app::complain("swarm bench noise --kernel " + why);
            return app::kExitBadInput;
        }
    }
    const auto started = std::chrono::steady_clock::now();
    const auto grid = noiseGrid(options);
    if (!grid) {
        app::complain(grid.error());
        return app::kExitBadInput;
    }
    const std::vector<config::ScenarioSpec>& specs = grid.value().specs;
    std::vector<std::vector<Outcome>> simulated;
    std::vector<Job> jobs = jobsFor(specs, options.reps, simulated);
    const int threads = core::threadsFor(options.threads);
    app::tell("swarm bench noise: " + std::to_string(jobs.size()) + " simulated runs (" +
              std::to_string(specs.size()) + " conditions x " + std::to_string(options.reps) + " seeds) on " +
              std::to_string(threads) + " threads");
    app::ProgressLine progress("swarm bench noise");
    if (const core::Status ran = runJobs(jobs, threads, &progress); !ran) {
        app::complain("swarm bench: " + ran.error());
        return app::kExitFailure;
    }
    int failedRuns = 0;
    const std::vector<std::vector<Outcome>> distributed =
        options.distributedReps > 0 ? runDistributedGrid(options, grid.value(), progress, failedRuns)
                                    : std::vector<std::vector<Outcome>>(specs.size());
    progress.finish();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

    const auto results = resultsDirectory(options.resultsDir);
    if (!results) {
        return app::kExitFailure;
    }
    std::ostringstream md, csv;
    writeNoiseTables(options, grid.value(), simulated, distributed, md, csv);
    if (!writeFile(*results / "noise.md", md.str()) || !writeFile(*results / "noise.csv", csv.str()) ||
        !writeNoisePlots(options, grid.value(), simulated, distributed, *results)) {
        return app::kExitFailure;
    }
    app::tellf("%s", md.str().c_str());
    app::tellf("wall time %.1f s (%zu simulated, %d distributed runs, %d failed); wrote %s\n", seconds,
               jobs.size(), options.distributedReps * static_cast<int>(specs.size()), failedRuns,
               results->string().c_str());
    return failedRuns == 0 ? app::kExitOk : app::kExitFailure;
}

}  // namespace swarm::bench
