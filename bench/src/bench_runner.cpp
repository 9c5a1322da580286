#include "swarm/bench/bench_runner.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "swarm/app/console.hpp"
#include "swarm/app/exit_code.hpp"
#include "swarm/bench/bench_commands.hpp"
#include "swarm/config/data_dir.hpp"
#include "swarm/launch/run_swarm.hpp"
#include "swarm/record/run_record.hpp"
#include "swarm/sim/simulation.hpp"

namespace swarm::bench {

std::optional<Outcome> distributedOutcome(launch::RunOptions run, const std::filesystem::path& dir) {
    run.outDir = (dir / "run").string();
    run.quiet = true;
    run.network.qosFile = SWARM_DEFAULT_QOS_FILE;
    if (launch::runSwarm(run) != app::kExitOk) {
        return std::nullopt;
    }
    const auto record = record::readRunDirectory((dir / "run").string());
    if (!record) {
        app::complain("swarm bench: " + record.error());
        return std::nullopt;
    }
    const record::RunSummary& s = record.value().summary;
    return Outcome{s.final.coverageRate, s.final.entropy, s.final.entropyNormalized, s.totalDistance,
                   s.convergenceTick};
}

std::vector<Job> jobsFor(const std::vector<config::ScenarioSpec>& specs, int reps,
                         std::vector<std::vector<Outcome>>& outcomes) {
    const auto perSpec = static_cast<std::size_t>(reps);
    outcomes.assign(specs.size(), std::vector<Outcome>(perSpec));
    std::vector<Job> jobs;
    for (std::size_t k = 0; k < specs.size(); ++k) {
        for (std::size_t r = 0; r < perSpec; ++r) {
            jobs.push_back({&specs[k], r + 1, &outcomes[k][r]});
        }
    }
    return jobs;
}

core::Status runJobs(std::vector<Job>& jobs, int threads, app::ProgressLine* progress) {
    std::atomic<std::size_t> next{0};
    std::atomic<std::size_t> done{0};
    std::mutex faultLock;
    std::optional<std::string> firstFault;
    // Only the calling thread draws the progress line.
    const auto caller = std::this_thread::get_id();
    const auto worker = [&] {
        for (std::size_t k = next++; k < jobs.size(); k = next++) {
            config::ScenarioSpec spec = *jobs[k].spec;
            spec.seed = jobs[k].seed;
            const record::RunRecord run = sim::runScenario(spec, {});
            if (run.fault) {
                const std::lock_guard<std::mutex> hold(faultLock);
                firstFault =
                    firstFault.value_or(spec.name + " seed " + std::to_string(spec.seed) + ": " + *run.fault);
            }
            *jobs[k].out = {run.summary.final.coverageRate, run.summary.final.entropy,
                            run.summary.final.entropyNormalized, run.summary.totalDistance,
                            run.summary.convergenceTick};
            ++done;
            if (progress != nullptr && std::this_thread::get_id() == caller) {
                progress->update(static_cast<double>(done.load()), static_cast<double>(jobs.size()), "runs");
            }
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
    if (progress != nullptr) {
        progress->finish();
    }
    if (firstFault) {
        return core::Error{*firstFault};
    }
    return {};
}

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

std::string fmt(const char* format, double a, double b, double c) {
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

render::Series coverageSeries(const std::string& name, const std::vector<double>& x,
                              const std::vector<Column>& columns) {
    render::Series s{name, x, {}, {}, {}, true};
    for (const Column& c : columns) {
        s.y.push_back(c.coverage.mean);
        s.yLow.push_back(c.coverage.ciLow);
        s.yHigh.push_back(c.coverage.ciHigh);
    }
    return s;
}

bool writePlot(const render::Plot& plot, const std::filesystem::path& path) {
    if (auto drawn = render::writePlotPng(plot, path.string()); !drawn) {
        app::complain(drawn.error());
        return false;
    }
    return true;
}

bool writeFile(const std::filesystem::path& path, const std::string& text) {
    std::ofstream out(path);
    out << text;
    if (!out) {
        app::complain(path.string() + ": write failed");
        return false;
    }
    return true;
}

std::optional<std::filesystem::path> resultsDirectory(const std::string& requested) {
    const std::filesystem::path dir = requested.empty()
                                          ? std::filesystem::path(config::dataDir()) / "docs" / "results"
                                          : std::filesystem::path(requested);
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) {
        app::complain(dir.string() + ": cannot create the results directory: " + ec.message());
        return std::nullopt;
    }
    return dir;
}

std::string paperProblemPath(int problem) {
    char name[32];
    std::snprintf(name, sizeof name, "p%02d.textproto", problem);
    return (std::filesystem::path(config::dataDir()) / "scenarios" / "paper" / name).string();
}

}  // namespace swarm::bench
