#include "swarm/launch/run_watch.hpp"

#include <sstream>

#include "swarm/app/exit_code.hpp"
#include "swarm/launch/process_plan.hpp"

namespace swarm::launch {

namespace {

bool diedBySignal(int status) {
    return status > 128;
}

}  // namespace

Step RunWatch::ended(Role role, int status, bool stopRequested, Clock::time_point now) {
    const bool restartable = diedBySignal(status) && !stopRequested;
    switch (role) {
        case Role::Monitor:
            if (restartable && monitorRestarts_ < kMaxRestarts) {
                ++monitorRestarts_;
                if (monitorDeadline_) {
                    // After the world's end the new monitor writes the summary from the record, within a
                    // grace of its own.
                    monitorDeadline_ = now + kMonitorGrace;
                }
                return Step::RestartMonitor;
            }
            return end(status == 0 ? app::kExitOk : app::kExitFailure, "");
        case Role::World:
            if (restartable && worldRestarts_ < kMaxRestarts) {
                ++worldRestarts_;
                return Step::RestartWorld;
            }
            // The run is over, or the world gave up on a swarm that did not assemble.
            monitorDeadline_ = now + kMonitorGrace;
            return Step::Continue;
        case Role::Delayer: {
            // Without it the agents' queued packets would be dropped.
            std::ostringstream why;
            why << "the netdelay process ended with status " << status
                << " (see logs/netdelay.log in the run directory)";
            return end(app::kExitFailure, why.str());
        }
        case Role::Agent:
        case Role::DiscoveryServer:
            return Step::Continue;  // the monitor reports a lost agent; the swarm goes on
    }
    return Step::Continue;
}

Step RunWatch::tick(Clock::time_point now) {
    if (monitorDeadline_ && now > *monitorDeadline_) {
        std::ostringstream why;
        why << "the monitor had not finished " << kMonitorGrace.count() / 1000 << " s after the world ended";
        return end(app::kExitFailure, why.str());
    }
    if (now - started_ > maxSeconds_) {
        std::ostringstream why;
        why << "the run took longer than --max-seconds " << maxSeconds_.count();
        return end(app::kExitFailure, why.str());
    }
    return Step::Continue;
}

Step RunWatch::end(int exitCode, std::string why) {
    exitCode_ = exitCode;
    why_ = std::move(why);
    return Step::End;
}

}  // namespace swarm::launch
