#pragma once
/// How often a robot beacons before tick 0, and how long the monitor lets one go unheard before it calls it
/// lost: one rule for the agents, which beacon, and the monitor, which counts the silence.

namespace swarm::dds {

/// Until tick 0 begins, an agent beacons where its robots stand at this period, not the tick's: neighbours
/// and the monitor discover and match them while the swarm is still assembling, and at the tick rate these
/// beacons alone saturated two cores at 200 agents while discovery was under way (docs/dds.md, Scale).
inline constexpr long long kAssemblyBeaconPeriodNs = 500'000'000;

/// How long a robot may go unheard before the monitor calls it lost, `sinceStartNs` after tick 0 began
/// (negative before). Once the run has ticked for `lostAfterNs`, that long: a beacon each `tickNs`. Before,
/// as many beacons at the assembly period, so that the same number of beacons missed in a row makes a robot
/// lost in either phase (at 1000 robots on two cores, a live robot once went 947 ms unheard while the swarm
/// assembled, against a deadline of two assembly beacons).
long long silenceDeadlineNs(long long lostAfterNs, long long tickNs, long long sinceStartNs);

}  // namespace swarm::dds
