#pragma once
/// What the `swarm bench` commands share: running many simulations on all cores, summarising them, and
/// writing result files.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "swarm/app/progress.hpp"
#include "swarm/bench/bench_commands.hpp"
#include "swarm/bench/stats.hpp"
#include "swarm/config/scenario.hpp"
#include "swarm/launch/run_swarm.hpp"
#include "swarm/render/render.hpp"

namespace swarm::bench {

/// The figures of one simulated run that the benchmark tables report.
struct Outcome {
    double coverage = 0.0;
    double entropy = 0.0;
    double entropyNormalized = 0.0;
    double distance = 0.0;
    std::optional<int> convergenceTick;
};

/// One distributed run (`swarm run`, one process per robot) with `run`'s settings, quiet, its run directory
/// `dir`; its figures as record::readRunDirectory reads them back, or nothing when the run failed (said why).
std::optional<Outcome> distributedOutcome(launch::RunOptions run, const std::filesystem::path& dir);

/// One run to do: `spec` with `seed`, its figures written to `out`.
struct Job {
    const config::ScenarioSpec* spec;
    std::uint64_t seed;
    Outcome* out;
};

/// One job per (spec, seed 1..reps), writing into `outcomes`, which is sized to specs x reps here.
std::vector<Job> jobsFor(const std::vector<config::ScenarioSpec>& specs, int reps,
                         std::vector<std::vector<Outcome>>& outcomes);

/// Runs every job on `threads` workers. Each job writes only its own Outcome, so results do not depend
/// on scheduling. `progress` (when given) shows the runs done. Fails with the first run's fault
/// (sim::Simulation::fault): a table must not hold the figures of a run that broke.
core::Status runJobs(std::vector<Job>& jobs, int threads, app::ProgressLine* progress = nullptr);

/// Mean, std and CI of each figure over a set of runs; `converged` counts the runs that converged.
struct Column {
    Describe coverage, entropy, entropyNormalized, distance, convergence;
    int converged = 0;
};
Column summarise(const std::vector<Outcome>& outcomes);

/// printf into a string (up to three numbers).
std::string fmt(const char* format, double a, double b = 0, double c = 0);
/// "123" or "123 (27/30)" or "none of 30": the mean convergence tick of the runs that converged.
std::string convergenceText(const Column& c, int reps);
/// A plot series of one figure per condition: the mean, with the 95 % CI as error bars.
render::Series coverageSeries(const std::string& name, const std::vector<double>& x,
                              const std::vector<Column>& columns);
/// Draws `plot` into `path`; false (with a message on stderr) on failure.
bool writePlot(const render::Plot& plot, const std::filesystem::path& path);
/// Writes `text` to `path`; false (with a message on stderr) on failure.
bool writeFile(const std::filesystem::path& path, const std::string& text);
/// The folder result tables go to (`requested`, or DATA/docs/results), created; nothing (and a message on
/// stderr) when it cannot be created.
std::optional<std::filesystem::path> resultsDirectory(const std::string& requested);
/// DATA/scenarios/paper/pNN.textproto: the paper's benchmark problem No. `problem` (Table 2).
std::string paperProblemPath(int problem);

}  // namespace swarm::bench
