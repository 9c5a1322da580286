#pragma once
/// When a swarm has converged: the one rule `swarm sim` and the monitor of a distributed run both judge by
/// (docs/algorithm.md, "Convergence").

#include <optional>

namespace swarm::core {

/// When the robots first act on a scheduled change (an area event, a failure, a partition's end).
enum class ChangeSeen {
    SameTick,  ///< swarm sim: the schedule is applied at the start of the tick, before the robots decide
    NextTick,  ///< a distributed run: the world publishes the change of tick t, the agents act on it at t + 1
};

/// The first tick of the swarm's current converged stretch: every alive robot says it has converged (at
/// least one is alive), every robot there is has been heard, and the robots have acted on the scenario's
/// last scheduled change.
class ConvergenceJudge {
  public:
    explicit ConvergenceJudge(ChangeSeen seen, std::optional<int> resumed = std::nullopt)
        : seen_(seen), tick_(resumed) {}
    /// The swarm after tick `tick`: `alive` robots, `converged` of them saying so; `allHeard` false while a
    /// robot is still to be heard (the monitor's; the simulator has every robot); `lastChangeTick` the
    /// scenario's last scheduled change (-1: none). True at the very tick a converged stretch begins.
    bool judge(int tick, int alive, int converged, bool allHeard, long long lastChangeTick);
    /// The first tick of the current converged stretch; none while the swarm has not converged.
    std::optional<int> tick() const { return tick_; }

  private:
    ChangeSeen seen_;
    std::optional<int> tick_;
};

}  // namespace swarm::core
