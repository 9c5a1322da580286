#include "swarm/core/convergence.hpp"

namespace swarm::core {

bool ConvergenceJudge::judge(int tick, int alive, int converged, bool allHeard, long long lastChangeTick) {
    const long long firstActedOn = seen_ == ChangeSeen::SameTick ? lastChangeTick : lastChangeTick + 1;
    if (!(allHeard && alive > 0 && converged == alive && tick >= firstActedOn)) {
        tick_.reset();
        return false;
    }
    if (tick_) {
        return false;
    }
    tick_ = tick;
    return true;
}

}  // namespace swarm::core
