// `swarm bench baselines`: the problems of the paper's Table 8 with DVF and each baseline controller,
// repeated, beside the paper's Table 8. docs/results/table8.* are written by this command only.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <vector>

#include "swarm/app/console.hpp"
#include "swarm/app/exit_code.hpp"
#include "swarm/bench/bench_commands.hpp"
#include "swarm/bench/bench_runner.hpp"
#include "swarm/bench/paper_reference.hpp"
#include "swarm/core/controllers.hpp"
#include "swarm/core/parallel.hpp"

namespace swarm::bench {
namespace {

/// Our controllers beside Table 8's columns.
struct Method {
    const char* controller;
    std::size_t paperColumn;  // in kTable8Methods
};
constexpr Method kMethods[] = {{"baps", 0}, {"kmeans-dcc", 1}, {"vfa", 2}, {"oavfa", 3}, {"dvf", 4}};
constexpr std::size_t kMethodCount = std::size(kMethods);

/// The rows of Table 8 asked for (indices into kTable8Problems): those of `problems`, all when it is empty.
std::vector<std::size_t> rowsFor(const std::vector<int>& problems) {
    std::vector<std::size_t> rows;
    for (std::size_t p = 0; p < kTable8Problems.size(); ++p) {
        if (problems.empty() ||
            std::find(problems.begin(), problems.end(), kTable8Problems[p]) != problems.end()) {
            rows.push_back(p);
        }
    }
    return rows;
}

/// The problems of Table 8's `rows` with each controller: row-major (problem, method).
core::Result<std::vector<config::ScenarioSpec>> scenarios(const std::vector<std::size_t>& rows) {
    std::vector<config::ScenarioSpec> specs;
    for (const std::size_t row : rows) {
        const int problem = kTable8Problems[row];
        for (const Method& m : kMethods) {
            config::Overrides chosen;
            chosen.controller = m.controller;
            auto spec = config::loadScenario(paperProblemPath(problem), chosen);
            if (!spec) {
                return core::Error{spec.error()};
            }
            specs.push_back(std::move(spec).value());
        }
    }
    return specs;
}

/// Each (problem, controller) of `specs` run `reps` times as real processes, seeds 1..reps, one run at a
/// time; the figures of the runs that completed, per spec.
std::vector<std::vector<Outcome>> runDistributedReps(const std::vector<config::ScenarioSpec>& specs,
                                                     const std::vector<std::size_t>& rows, int reps,
                                                     const std::filesystem::path& root,
                                                     const std::chrono::steady_clock::time_point started,
                                                     app::ProgressLine& progress) {
    std::vector<std::vector<Outcome>> outcomes(specs.size());
    const std::size_t total = specs.size() * static_cast<std::size_t>(reps);
    app::tellf("swarm bench baselines: %zu distributed runs, one at a time, run directories under %s\n",
               total, root.string().c_str());
    std::size_t done = 0;
    for (std::size_t k = 0; k < specs.size(); ++k) {
        const int problem = kTable8Problems[rows[k / kMethodCount]];
        const char* controller = kMethods[k % kMethodCount].controller;
        for (int r = 1; r <= reps; ++r) {
            launch::RunOptions run;
            run.scenario = paperProblemPath(problem);
            run.overrides.seed = static_cast<std::uint64_t>(r);
            run.overrides.controller = controller;
            run.maxSeconds = 600;
            char name[64];
            std::snprintf(name, sizeof name, "p%02d-%s-seed%d", problem, controller, r);
            progress.finish();  // swarm run prints its own lines
            const auto outcome = distributedOutcome(run, root / name);
            ++done;
            const double elapsed =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
            progress.print(
                fmt("  [%.0f/%.0f] ", static_cast<double>(done), static_cast<double>(total)) + "No. " +
                std::to_string(problem) + ", " + controller + ", seed " + std::to_string(r) + ": " +
                (outcome ? fmt("coverage %.2f %%", 100.0 * outcome->coverage) : std::string("FAILED")) +
                fmt("  (%.0f s elapsed)", elapsed));
            if (outcome) {
                outcomes[k].push_back(*outcome);
            }
        }
    }
    progress.finish();
    return outcomes;
}

std::string baselinesCommand(const BenchBaselinesOptions& options) {
    std::string command =
        "swarm bench baselines --reps " + std::to_string(options.reps) +
        (options.distributedReps > 0 ? " --distributed-reps " + std::to_string(options.distributedReps)
                                     : std::string());
    for (const int problem : options.problems) {
        command += " --problem " + std::to_string(problem);
    }
    return command;
}

/// What table8.md says of itself, and the header rows of both tables.
void writeTable8Headers(const BenchBaselinesOptions& options, std::ostringstream& md,
                        std::ostringstream& csv) {
    const bool withDistributed = options.distributedReps > 0;
    md << "# Table 8 analog: DVF and the paper's baselines\n\n"
       << "Generated by `" << baselinesCommand(options) << "` (" << options.reps
       << " runs per problem and controller, seeds 1.." << options.reps
       << ", the controllers and their constants of docs/controllers.md). Do not edit: run the command "
          "again.\n\n"
       << "Coverage and CI in percent; H is Eq. 16 (the paper's \"uniformity\"), H/ln n its normalised form; "
          "time is the convergence tick (mean over the runs that converged).\n\n"
       << (withDistributed ? "\"Dist.\" columns: the distributed runs (one process per robot, seeds 1.." +
                                 std::to_string(options.distributedReps) + "), over those that completed.\n\n"
                           : std::string())
       << "| No. | Controller | Coverage | 95 % CI | Paper coverage | H | H/ln n | Paper uniformity | "
          "Distance "
          "| Paper distance | Time (ticks) | Paper time |"
       << (withDistributed ? " Dist. coverage | Dist. runs |" : "") << "\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|" << (withDistributed ? "---|---|" : "") << "\n";
    csv << "problem,controller,agents,coverage_mean,coverage_ci_low,coverage_ci_high,entropy_mean,"
           "entropy_normalized_mean,distance_mean,convergence_tick_mean,converged_runs,runs,paper_coverage,"
           "paper_uniformity,paper_distance,paper_time"
        << (withDistributed ? ",dist_coverage_mean,dist_runs" : "") << "\n";
}

/// One problem and controller: simulated `c` and the distributed runs beside the paper's cell.
struct Table8Row {
    int problem = 0;
    const char* controller = "";
    int agents = 0;
    Column simulated;
    const std::vector<Outcome>& distributed;
    const PaperMethodCell& paper;
};

void writeTable8Row(const BenchBaselinesOptions& options, const Table8Row& row, std::ostringstream& md,
                    std::ostringstream& csv) {
    const bool withDistributed = options.distributedReps > 0;
    const Column& c = row.simulated;
    const PaperMethodCell& paper = row.paper;
    md << "| " << row.problem << " | " << row.controller << " | " << fmt("%.2f %%", c.coverage.mean) << " | "
       << fmt("[%.1f, %.1f]", c.coverage.ciLow, c.coverage.ciHigh) << " | "
       << fmt("%.2f %%", paper.coveragePercent) << " | " << fmt("%.2f", c.entropy.mean) << " | "
       << fmt("%.3f", c.entropyNormalized.mean) << " | " << fmt("%.2f", paper.uniformity) << " | "
       << fmt("%.1f", c.distance.mean) << " | " << fmt("%.1f", paper.distance) << " | "
       << convergenceText(c, options.reps) << " | " << fmt("%.0f", paper.time) << " |";
    const Column d = summarise(row.distributed);
    if (withDistributed) {
        md << " " << (row.distributed.empty() ? std::string("failed") : fmt("%.2f %%", d.coverage.mean))
           << " | " << row.distributed.size() << " of " << options.distributedReps << " |";
    }
    md << "\n";
    csv << row.problem << ',' << row.controller << ',' << row.agents << ','
        << fmt("%.4f,%.4f,%.4f", c.coverage.mean, c.coverage.ciLow, c.coverage.ciHigh) << ','
        << fmt("%.4f,%.4f", c.entropy.mean, c.entropyNormalized.mean) << ',' << fmt("%.3f", c.distance.mean)
        << ',' << (c.converged > 0 ? fmt("%.2f", c.convergence.mean) : "") << ',' << c.converged << ','
        << options.reps << ','
        << fmt("%.2f,%.2f,%.2f", paper.coveragePercent, paper.uniformity, paper.distance) << ','
        << fmt("%.0f", paper.time);
    if (withDistributed) {
        csv << ',' << (row.distributed.empty() ? "" : fmt("%.4f", d.coverage.mean)) << ','
            << row.distributed.size();
    }
    csv << '\n';
}

/// table8.md, table8.csv and table8.png in `results`.
bool writeTable8(const BenchBaselinesOptions& options, const std::vector<std::size_t>& rows,
                 const std::vector<config::ScenarioSpec>& specs,
                 const std::vector<std::vector<Outcome>>& outcomes,
                 const std::vector<std::vector<Outcome>>& distributed, const std::filesystem::path& results,
                 std::string& markdown) {
    std::ostringstream md, csv;
    writeTable8Headers(options, md, csv);
    std::vector<std::vector<Column>> byMethod(kMethodCount);
    std::vector<std::vector<double>> positions(kMethodCount);
    std::vector<std::string> labels;
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const std::size_t p = rows[i];
        const int problem = kTable8Problems[p];
        labels.push_back("No. " + std::to_string(problem));
        for (std::size_t m = 0; m < kMethodCount; ++m) {
            const std::size_t k = i * kMethodCount + m;
            const Column c = summarise(outcomes[k]);
            byMethod[m].push_back(c);
            positions[m].push_back(static_cast<double>(i) + 0.14 * (static_cast<double>(m) - 2.0));
            writeTable8Row(options,
                           {problem, kMethods[m].controller, specs[k].agents, c, distributed[k],
                            kPaperTable8[p][kMethods[m].paperColumn]},
                           md, csv);
        }
    }
    std::vector<render::Series> series;
    for (std::size_t m = 0; m < kMethodCount; ++m) {
        series.push_back(coverageSeries(kMethods[m].controller, positions[m], byMethod[m]));
    }
    const render::Plot plot{
        "Coverage per controller on Table 8's problems (" + std::to_string(options.reps) + " seeds, 95 % CI)",
        "problem (Table 2)",
        "coverage (%)",
        series,
        std::nullopt,
        100.0,
        labels};
    markdown = md.str();
    return writeFile(results / "table8.md", md.str()) && writeFile(results / "table8.csv", csv.str()) &&
           writePlot(plot, results / "table8.png");
}

}  // namespace

int runBenchBaselines(const BenchBaselinesOptions& options) {
    const auto started = std::chrono::steady_clock::now();
    const int threads = core::threadsFor(options.threads);
    const std::vector<std::size_t> rows = rowsFor(options.problems);
    const auto specs = scenarios(rows);
    if (!specs) {
        app::complain(specs.error());
        return app::kExitBadInput;
    }
    std::vector<std::vector<Outcome>> outcomes;
    std::vector<Job> jobs = jobsFor(specs.value(), options.reps, outcomes);
    app::tellf("swarm bench baselines: %zu runs (%zu problems x %zu controllers x %d reps) on %d threads\n",
               jobs.size(), rows.size(), kMethodCount, options.reps, threads);
    app::ProgressLine progress("swarm bench baselines");
    if (const core::Status ran = runJobs(jobs, threads, &progress); !ran) {
        app::complain("swarm bench: " + ran.error());
        return app::kExitFailure;
    }
    const std::vector<std::vector<Outcome>> distributed =
        options.distributedReps > 0
            ? runDistributedReps(
                  specs.value(), rows, options.distributedReps,
                  std::filesystem::absolute(options.runsDir.empty()
                                                ? std::filesystem::path("runs") / "bench-baselines"
                                                : std::filesystem::path(options.runsDir)),
                  started, progress)
            : std::vector<std::vector<Outcome>>(specs.value().size());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const auto results = resultsDirectory(options.resultsDir);
    std::string markdown;
    if (!results || !writeTable8(options, rows, specs.value(), outcomes, distributed, *results, markdown)) {
        return app::kExitFailure;
    }
    app::tell(markdown);
    app::tellf("wall time %.3f s for %zu simulated and %zu distributed runs; wrote %s\n", seconds,
               jobs.size(), distributed.size() * static_cast<std::size_t>(options.distributedReps),
               results->string().c_str());
    return app::kExitOk;
}

}  // namespace swarm::bench
