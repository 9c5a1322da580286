// `swarm replay RUN_DIR`: a recorded run (swarm sim --out, or a distributed run's directory) drawn again
// from its positions.bin, areas/ and metrics.csv: as pictures, or played on the live dashboard.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <thread>

#include "swarm/app/console.hpp"
#include "swarm/app/exit_code.hpp"
#include "swarm/app/process.hpp"
#include "swarm/cli/commands.hpp"
#include "swarm/record/run_journal.hpp"
#include "swarm/render/render.hpp"
#include "swarm/web/dashboard.hpp"

namespace swarm::cli {
namespace {

/// Plays the frames on the dashboard at `speed` times the recorded tick rate, then keeps the last one
/// up until a stop request or `holdSeconds`.
void play(const record::RunRecord& run, web::DashboardState& state, double speed, double holdSeconds) {
    const auto tickDuration = std::chrono::duration<double, std::milli>(run.summary.tickMs / speed);
    std::size_t area = 0;
    std::size_t sample = 0;
    auto next = std::chrono::steady_clock::now();
    for (const record::Frame& frame : run.frames) {
        if (app::stopRequested()) {
            return;
        }
        while (area + 1 < run.areas.size() && run.areas[area + 1].tick <= frame.tick) {
            ++area;
        }
        if (frame.tick == run.frames.front().tick || run.areas[area].tick == frame.tick) {
            state.setMap(run.areas[area].grid, run.areas[area].version);
        }
        while (sample + 1 < run.series.size() && run.series[sample].tick < frame.tick) {
            ++sample;
        }
        state.setFrame(frame, run.series[sample], 0.0);
        next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(tickDuration);
        std::this_thread::sleep_until(next);
    }
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(holdSeconds);
    while (!app::stopRequested() && std::chrono::steady_clock::now() < until) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
}

}  // namespace

int runReplay(const ReplayOptions& options) {
    auto loaded = record::readRunDirectory(options.runDir);
    if (!loaded) {
        app::complain(loaded.error());
        return app::kExitBadInput;
    }
    const record::RunRecord& run = loaded.value();
    app::tellf("swarm replay: %s (%s), %zu ticks recorded (%d..%d), %zu robots, %zu area versions\n",
               run.summary.scenario.c_str(), run.summary.mode.c_str(), run.frames.size(),
               run.frames.front().tick, run.frames.back().tick, run.frames.back().robots.size(),
               run.areas.size());
    if (!options.png && !options.webPort) {
        app::tellf("  give --png to draw its pictures again, or --web PORT to play it on the dashboard\n");
        return app::kExitOk;
    }
    if (options.png) {
        const std::string out = options.outDir.value_or(options.runDir);
        if (auto made = record::makeRunDirectory(out); !made) {
            app::complain(made.error());
            return app::kExitFailure;
        }
        if (auto drawn = render::writeRunPictures(run, out); !drawn) {
            app::complain(drawn.error());
            return app::kExitFailure;
        }
        app::tellf("  wrote %s/{snapshot_start,snapshot_middle,snapshot_end,coverage,distance}.png\n",
                   out.c_str());
    }
    if (options.webPort) {
        web::DashboardState state(run.summary.scenario + " (replay)", run.summary.rCovCells);
        auto server =
            web::DashboardServer::start(state, options.webAddress, *options.webPort, web::defaultWebDir());
        if (!server) {
            app::complain(server.error());
            return app::kExitFailure;
        }
        app::tellf("  dashboard at %s (Ctrl-C to stop)\n", server.value()->url().c_str());
        app::installStopHandlers();
        const auto started = std::chrono::steady_clock::now();
        play(run, state, options.speed, options.holdSeconds);
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        app::tellf("  dashboard: %llu updates served in %.1f s (%.1f per second)\n",
                   static_cast<unsigned long long>(server.value()->stateRequests()), seconds,
                   static_cast<double>(server.value()->stateRequests()) / seconds);
    }
    return app::kExitOk;
}

}  // namespace swarm::cli
