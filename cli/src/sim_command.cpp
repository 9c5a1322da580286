#include <cstdio>
#include <filesystem>
#include <iostream>

#include "swarm/app/console.hpp"
#include "swarm/app/exit_code.hpp"
#include "swarm/app/progress.hpp"
#include "swarm/cli/commands.hpp"
#include "swarm/config/data_dir.hpp"
#include "swarm/core/parallel.hpp"
#include "swarm/render/render.hpp"
#include "swarm/sim/simulation.hpp"

namespace swarm::cli {
namespace {

/// The progress line's detail: the tick, the coverage of the last sample when the run records (measuring
/// it here would cost a sample per redraw), and how many robots have converged.
std::string progressDetail(const sim::Simulation& sim, const record::RunRecord& soFar) {
    char detail[112];
    if (soFar.series.empty()) {
        std::snprintf(detail, sizeof detail, "tick %d  converged %d/%d", sim.tick(), sim.convergedCount(),
                      sim.aliveCount());
    } else {
        std::snprintf(detail, sizeof detail, "tick %d  coverage %.2f %% (tick %d)  converged %d/%d",
                      sim.tick(), 100.0 * soFar.series.back().placement.coverageRate,
                      soFar.series.back().tick, sim.convergedCount(), sim.aliveCount());
    }
    return detail;
}

}  // namespace

int runSim(const SimOptions& options) {
    const std::string path = config::resolveScenarioPath(options.scenario);
    core::Result<config::ScenarioSpec> spec = config::loadScenario(path, options.overrides);
    if (!spec) {
        app::complain(spec.error());
        return app::kExitBadInput;
    }
    const config::ScenarioSpec& s = spec.value();
    app::tellf("swarm sim: %s: %d robots (%s) on %s (%d x %d, %d area cells), seed %llu\n", s.name.c_str(),
               s.agents, core::controllerName(s.controller).c_str(), s.mapPath.c_str(), s.map.width(),
               s.map.height(), s.map.insideCount(), static_cast<unsigned long long>(s.seed));
    const sim::RunSettings settings{options.outDir.has_value(),
                                    options.sampleEveryTicks.value_or(sim::defaultSampleEveryTicks(s.agents)),
                                    core::threadsFor(options.threads)};
    app::ProgressLine progress("swarm sim " + s.name);
    const record::RunRecord run =
        sim::runScenario(s, settings, [&](const sim::Simulation& sim, const record::RunRecord& soFar) {
            if (progress.due()) {
                progress.update(sim.tick(), s.maxTicks, progressDetail(sim, soFar));
            }
        });
    progress.finish();
    if (run.fault) {
        app::complain("swarm sim: " + *run.fault + "; the run stops and writes no record");
        return app::kExitFailure;
    }
    const record::RunSummary& r = run.summary;
    if (r.convergenceTick) {
        app::tellf("  converged at tick %d (%.1f s at %.0f ms per tick)\n", *r.convergenceTick,
                   *r.convergenceTick * r.tickMs / 1000.0, r.tickMs);
    } else {
        app::tellf("  not converged after %d ticks (the tick limit)\n", r.ticks);
    }
    app::tellf(
        "  coverage %.2f %% (r_cov %.3g cells)  entropy %.3f (%.3f of ln n)  "
        "nearest-neighbour %.2f cells (cv %.2f)  distance %.1f cells\n",
        100.0 * r.final.coverageRate, r.rCovCells, r.final.entropy, r.final.entropyNormalized,
        r.final.nearestNeighbourMean, r.final.nearestNeighbourCv, r.totalDistance);
    if (options.outDir) {
        if (auto written = render::writeRunDirectoryAndPictures(run, *options.outDir, settings.threads);
            !written) {
            app::complain(written.error());
            return app::kExitFailure;
        }
        app::tellf(
            "  wrote %s/{summary.json,final_positions.csv,metrics.csv,positions.bin,areas/,"
            "snapshot_{start,middle,end}.png,coverage.png,distance.png}\n",
            options.outDir->c_str());
        if (settings.sampleEveryTicks > 1) {
            app::tellf("  metrics.csv and positions.bin: every %d ticks and the last (--sample-every)\n",
                       settings.sampleEveryTicks);
        }
    }
    return app::kExitOk;
}

}  // namespace swarm::cli
