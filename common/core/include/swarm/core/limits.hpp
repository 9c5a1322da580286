#pragma once
/// The sizes a run may have, in one place: the scenario parser, the command line and the record reader
/// all refuse what lies outside them.

namespace swarm::core {

/// Robots in one simulated run (`swarm run` has its own, lower limit per host: launch/run_swarm.hpp).
inline constexpr int kMaxAgents = 100000;
/// Ticks in one run.
inline constexpr int kMaxTicks = 10'000'000;

}  // namespace swarm::core
