#pragma once
/// When the agent runs its ticks. Pure.

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace swarm::agent {

/// The first tick an agent runs when the run clock is at `tickNow` (negative before tick 0): the next one
/// to start, and never tick 0, which is the placement.
inline long long firstTick(long long tickNow) {
    return std::max<long long>(1, tickNow + 1);
}

/// How far into each tick a process runs its tick: a fraction of the first 40 % of the tick, spread by its
/// first robot's id (the golden-ratio sequence, so any run of consecutive ids covers the range evenly). All
/// processes ticking at the tick's start queued a hundred of them on two cores, and their beacon writes took
/// tens of milliseconds of wall time each (docs/dds.md, Robots sharing a process); spread, a beacon of tick t
/// still goes out before the monitor samples tick t at half the tick.
inline long long tickPhaseNs(std::uint32_t firstRobot, long long tickNs) {
    constexpr double kGolden = 0.6180339887498949;
    return static_cast<long long>(std::fmod(firstRobot * kGolden, 1.0) * 0.4 * static_cast<double>(tickNs));
}

struct NextTick {
    long long tick = 0;
    std::uint32_t skipped = 0;  ///< ticks whose start had passed before this one's work was done
};

/// The tick after `tick` once its work is done with the clock at `tickNow`: the next to start. Ticks whose
/// start has already passed are skipped and counted (a late robot does not run two ticks' work at once).
inline NextTick nextTick(long long tick, long long tickNow) {
    const long long due = tickNow + 1;
    return {std::max(tick + 1, due), static_cast<std::uint32_t>(std::max(0LL, due - tick - 1))};
}

}  // namespace swarm::agent
