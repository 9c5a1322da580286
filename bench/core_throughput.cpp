// Agent-steps per second of the DVF core on one core: benchmark No. 4 (star map, 47 robots), run past
// convergence so that every tick is a full tick. Prints the figures and the command that made them.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "swarm/config/scenario.hpp"
#include "swarm/sim/simulation.hpp"

int main(int argc, char** argv) {
    const std::string path = std::string(SWARM_SOURCE_DIR) + "/scenarios/paper/p04.textproto";
    const int ticks = argc > 1 ? std::atoi(argv[1]) : 20000;
    if (ticks < 1) {
        std::fprintf(stderr, "usage: %s [TICKS >= 1]\n", argv[0]);
        return 2;
    }
    auto loaded = swarm::config::loadScenario(path);
    if (!loaded) {
        std::fprintf(stderr, "%s\n", loaded.error().c_str());
        return 2;
    }
    for (const bool hold : {false, true}) {
        swarm::config::ScenarioSpec spec = loaded.value();
        spec.stopAtConvergence = false;
        spec.maxTicks = ticks;
        auto dvf = std::get<swarm::core::DvfParams>(spec.controller);  // the throughput of DVF
        dvf.holdWhenConverged = hold;
        spec.controller = dvf;
        swarm::sim::Simulation sim(spec);
        const auto start = std::chrono::steady_clock::now();
        while (sim.step()) {
        }
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const double steps = static_cast<double>(spec.agents) * sim.tick();
        std::printf(
            "%-34s %d agents x %d ticks = %.0f agent-steps in %.3f s: %.2f M agent-steps/s (one core)\n",
            hold ? "converged robots hold (default):" : "robots never hold:", spec.agents, sim.tick(), steps,
            seconds, steps / seconds / 1e6);
    }
    std::printf("command: %s %d\n", argv[0], ticks);
    return 0;
}
