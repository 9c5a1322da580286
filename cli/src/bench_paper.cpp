// `swarm bench paper`: Table 2's problems, repeated, summarised beside the paper's Table 3 (and, with
// --noise, Tables 5-7). The tables under docs/results/ are written by this command only.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>
#include <vector>

#include "swarm/cli/commands.hpp"
#include "swarm/cli/paper_reference.hpp"
#include "swarm/cli/stats.hpp"
#include "swarm/sim/simulation.hpp"

namespace swarm::cli {
namespace {

struct Outcome {
    double coverage = 0.0;
    double entropy = 0.0;
    double entropyNormalized = 0.0;
    double distance = 0.0;
    std::optional<int> convergenceTick;
};

struct Job {
    const config::ScenarioSpec* spec;
    std::uint64_t seed;
    Outcome* out;
};

/// Runs every job on `threads` workers. Each job writes only its own Outcome, so results do not
/// depend on scheduling.
void runJobs(std::vector<Job>& jobs, int threads) {
    std::atomic<std::size_t> next{0};
    const auto worker = [&] {
        for (std::size_t k = next++; k < jobs.size(); k = next++) {
            config::ScenarioSpec spec = *jobs[k].spec;
            spec.seed = jobs[k].seed;
            const record::RunRecord run = sim::runScenario(spec, false);
            *jobs[k].out = {run.summary.final.coverageRate, run.summary.final.entropy,
                            run.summary.final.entropyNormalized, run.summary.totalDistance,
                            run.summary.convergenceTick};
        }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) {
        pool.emplace_back(worker);
    }
    worker();
    for (std::thread& t : pool) {
        t.join();
    }
}

struct Column {
    Describe coverage, entropy, entropyNormalized, distance, convergence;
    int converged = 0;
};

Column summarise(const std::vector<Outcome>& outcomes) {
    std::vector<double> coverage, entropy, normalized, distance, convergence;
    for (const Outcome& o : outcomes) {
        coverage.push_back(100.0 * o.coverage);
        entropy.push_back(o.entropy);
        normalized.push_back(o.entropyNormalized);
        distance.push_back(o.distance);
        if (o.convergenceTick) {
            convergence.push_back(*o.convergenceTick);
        }
    }
    return {describe(coverage), describe(entropy),     describe(normalized),
            describe(distance), describe(convergence), static_cast<int>(convergence.size())};
}

std::string problemPath(int problem) {
    char name[32];
    std::snprintf(name, sizeof name, "p%02d.textproto", problem);
    return (std::filesystem::path(dataDir()) / "scenarios" / "paper" / name).string();
}

std::string fmt(const char* format, double a, double b = 0, double c = 0) {
    char buffer[96];
    std::snprintf(buffer, sizeof buffer, format, a, b, c);
    return buffer;
}

std::string convergenceText(const Column& c, int reps) {
    if (c.converged == 0) {
        return "none of " + std::to_string(reps);
    }
    return fmt("%.0f", c.convergence.mean) +
           (c.converged < reps ? " (" + std::to_string(c.converged) + "/" + std::to_string(reps) + ")" : "");
}

bool writeFile(const std::filesystem::path& path, const std::string& text) {
    std::ofstream out(path);
    out << text;
    if (!out) {
        std::cerr << path.string() << ": write failed\n";
        return false;
    }
    return true;
}

std::string commandLine(const BenchPaperOptions& o) {
    return "swarm bench paper --reps " + std::to_string(o.reps) + (o.noise ? " --noise" : "");
}

}  // namespace

int runBenchPaper(const BenchPaperOptions& options) {
    const auto started = std::chrono::steady_clock::now();
    const int threads = options.threads > 0
                            ? options.threads
                            : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    std::vector<config::ScenarioSpec> problems;
    for (const PaperTable3Row& row : kPaperTable3) {
        auto spec = config::loadScenario(problemPath(row.problem));
        if (!spec) {
            std::cerr << spec.error() << "\n";
            return kExitBadInput;
        }
        problems.push_back(std::move(spec).value());
    }

    // Noise variants: problems 3, 5 and 20 under every Table 4 condition.
    std::vector<config::ScenarioSpec> noisy;
    if (options.noise) {
        for (const int problem : kNoiseProblems) {
            for (const NoiseCondition& condition : kNoiseConditions) {
                config::ScenarioSpec spec = problems[problem - 1];
                spec.noise.rangeNoiseFactor = condition.rangeNoiseFactor;
                spec.link.lossProbability = condition.dropProbability;
                spec.noise.actuatorDelayTicks = condition.actuatorDelayMs / spec.tickMs;
                noisy.push_back(std::move(spec));
            }
        }
    }

    const std::size_t reps = static_cast<std::size_t>(options.reps);
    std::vector<std::vector<Outcome>> outcomes(problems.size() + noisy.size(), std::vector<Outcome>(reps));
    std::vector<Job> jobs;
    for (std::size_t p = 0; p < problems.size() + noisy.size(); ++p) {
        const config::ScenarioSpec* spec = p < problems.size() ? &problems[p] : &noisy[p - problems.size()];
        for (std::size_t r = 0; r < reps; ++r) {
            jobs.push_back({spec, r + 1, &outcomes[p][r]});
        }
    }
    std::printf("swarm bench paper: %zu runs (%zu scenarios x %d reps, seeds 1..%d) on %d threads\n",
                jobs.size(), outcomes.size(), options.reps, options.reps, threads);
    runJobs(jobs, threads);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

    const std::filesystem::path results = options.resultsDir.empty()
                                              ? std::filesystem::path(dataDir()) / "docs" / "results"
                                              : std::filesystem::path(options.resultsDir);
    std::error_code ec;
    std::filesystem::create_directories(results, ec);
    if (ec) {
        std::cerr << results.string() << ": cannot create the results directory: " << ec.message() << "\n";
        return kExitFailure;
    }

    std::ostringstream md, csv;
    md << "# Table 3 analog: DVF on the paper's 20 benchmark problems\n\n"
       << "Generated by `" << commandLine(options) << "` (" << options.reps << " runs per problem, seeds 1.."
       << options.reps << ", r_cov " << problems[0].rCovCells
       << " cells, defaults of docs/algorithm.md). Do not edit: run the command again.\n\n"
       << "Coverage, CI and std in percent. H is Eq. 16 with our C_i (docs/algorithm.md); H/ln n is its "
          "normalised form. Time is the convergence tick (mean over the runs that converged).\n\n"
       << "| No. | Scenario | n | Coverage | 95 % CI | Std | Paper coverage | H | H/ln n | Paper uniformity "
          "| Distance | Paper distance | Time (ticks) | Paper time |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    csv << "problem,scenario,agents,coverage_mean,coverage_ci_low,coverage_ci_high,coverage_std,entropy_mean,"
           "entropy_normalized_mean,distance_mean,convergence_tick_mean,converged_runs,runs,paper_coverage,"
           "paper_uniformity,paper_distance,paper_time\n";
    for (std::size_t p = 0; p < problems.size(); ++p) {
        const Column c = summarise(outcomes[p]);
        const PaperTable3Row& paper = kPaperTable3[p];
        md << "| " << paper.problem << " | " << problems[p].name << " | " << problems[p].agents << " | "
           << fmt("%.2f %%", c.coverage.mean) << " | "
           << fmt("[%.1f, %.1f]", c.coverage.ciLow, c.coverage.ciHigh) << " | "
           << fmt("%.1f %%", c.coverage.sd) << " | " << fmt("%.2f %%", paper.coveragePercent) << " | "
           << fmt("%.2f", c.entropy.mean) << " | " << fmt("%.3f", c.entropyNormalized.mean) << " | "
           << fmt("%.2f", paper.uniformity) << " | " << fmt("%.1f", c.distance.mean) << " | "
           << fmt("%.1f", paper.distance) << " | " << convergenceText(c, options.reps) << " | "
           << fmt("%.0f", paper.time) << " |\n";
        csv << paper.problem << ',' << problems[p].name << ',' << problems[p].agents << ','
            << fmt("%.4f,%.4f,%.4f", c.coverage.mean, c.coverage.ciLow, c.coverage.ciHigh) << ','
            << fmt("%.4f,%.4f,%.4f", c.coverage.sd, c.entropy.mean, c.entropyNormalized.mean) << ','
            << fmt("%.3f", c.distance.mean) << ',' << (c.converged > 0 ? fmt("%.2f", c.convergence.mean) : "")
            << ',' << c.converged << ',' << options.reps << ','
            << fmt("%.2f,%.2f,%.2f", paper.coveragePercent, paper.uniformity, paper.distance) << ','
            << fmt("%.0f", paper.time) << '\n';
    }
    if (!writeFile(results / "table3.md", md.str()) || !writeFile(results / "table3.csv", csv.str())) {
        return kExitFailure;
    }
    std::cout << md.str() << "\n";

    if (options.noise) {
        std::ostringstream nmd, ncsv;
        nmd << "# Tables 5-7 analog: DVF under the paper's Table 4 noise\n\n"
            << "Generated by `" << commandLine(options) << "` (" << options.reps
            << " runs per condition). Distance noise: range error sigma = a * d_max; communication noise: "
               "each "
               "beacon lost on its link with the given probability (link.loss; the last heard position is "
               "used for up to "
            << problems[0].noise.staleTicks << " ticks); actuator delay at " << problems[0].tickMs
            << " ms per tick.\n\n";
        ncsv << "problem,condition,coverage_mean,coverage_std,entropy_mean,entropy_normalized_mean,distance_"
                "mean,"
                "converged_runs,runs,paper_coverage,paper_uniformity,paper_distance\n";
        for (std::size_t t = 0; t < kNoiseProblems.size(); ++t) {
            nmd << "## No. " << kNoiseProblems[t] << " (Table " << 5 + t << ")\n\n"
                << "| Condition | Coverage | Std | Paper coverage | H | H/ln n | Paper uniformity | Distance "
                   "| "
                   "Paper distance | Converged |\n|---|---|---|---|---|---|---|---|---|---|\n";
            for (std::size_t k = 0; k < kNoiseConditions.size(); ++k) {
                const Column c = summarise(outcomes[problems.size() + t * kNoiseConditions.size() + k]);
                const PaperNoiseCell& paper = kPaperNoiseTables[t][k];
                nmd << "| " << kNoiseConditions[k].label << " | " << fmt("%.2f %%", c.coverage.mean) << " | "
                    << fmt("%.1f %%", c.coverage.sd) << " | " << fmt("%.2f %%", paper.coveragePercent)
                    << " | " << fmt("%.2f", c.entropy.mean) << " | " << fmt("%.3f", c.entropyNormalized.mean)
                    << " | " << fmt("%.2f", paper.uniformity) << " | " << fmt("%.1f", c.distance.mean)
                    << " | " << fmt("%.1f", paper.distance) << " | " << c.converged << "/" << options.reps
                    << " |\n";
                ncsv << kNoiseProblems[t] << ",\"" << kNoiseConditions[k].label << "\","
                     << fmt("%.4f,%.4f,%.4f", c.coverage.mean, c.coverage.sd, c.entropy.mean) << ','
                     << fmt("%.4f,%.3f", c.entropyNormalized.mean, c.distance.mean) << ',' << c.converged
                     << ',' << options.reps << ','
                     << fmt("%.2f,%.2f,%.2f", paper.coveragePercent, paper.uniformity, paper.distance)
                     << '\n';
            }
            nmd << "\n";
        }
        if (!writeFile(results / "noise.md", nmd.str()) || !writeFile(results / "noise.csv", ncsv.str())) {
            return kExitFailure;
        }
        std::cout << nmd.str();
    }
    std::printf("wall time %.3f s for %zu runs; wrote %s\n", seconds, jobs.size(), results.string().c_str());
    return kExitOk;
}

}  // namespace swarm::cli
