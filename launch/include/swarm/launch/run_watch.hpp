#pragma once
/// What `swarm run` does when one of its processes ends, and when the run is over: the launcher's rules of
/// docs/dds.md ("When a process dies") as a pure state machine, fed the ends it sees and the time.

#include <chrono>
#include <optional>
#include <string>

namespace swarm::launch {

/// How long the monitor has, after the world has ended, to write what it has.
inline constexpr std::chrono::milliseconds kMonitorGrace{10'000};

enum class Role { World, Monitor, Agent, DiscoveryServer, Delayer };

/// What the launcher does next.
enum class Step {
    Continue,        ///< nothing to do
    RestartMonitor,  ///< start the monitor again: it continues the record
    RestartWorld,    ///< start the world again with its arguments: it resumes the run
    End,             ///< the run is over; exitCode() and why() say how
};

class RunWatch {
  public:
    using Clock = std::chrono::steady_clock;

    RunWatch(Clock::time_point started, std::chrono::duration<double> maxSeconds)
        : started_(started), maxSeconds_(maxSeconds) {}

    /// A process of `role` ended with `status` (exit code, or 128 + signal) at `now`. Only a monitor or
    /// world that died by a signal is started again, up to kMaxRestarts times and not while stopping: one
    /// that exited meant to, and would do the same again.
    Step ended(Role role, int status, bool stopRequested, Clock::time_point now);
    /// The time has come to end: the monitor's grace after the world's end is over, or --max-seconds.
    Step tick(Clock::time_point now);

    int monitorRestarts() const { return monitorRestarts_; }
    int worldRestarts() const { return worldRestarts_; }
    /// Once ended: app::ExitCode, and the message for the user when it failed ("" when there is none).
    int exitCode() const { return exitCode_; }
    const std::string& why() const { return why_; }

  private:
    Step end(int exitCode, std::string why);

    Clock::time_point started_;
    std::chrono::duration<double> maxSeconds_;
    std::optional<Clock::time_point> monitorDeadline_;
    int monitorRestarts_ = 0;
    int worldRestarts_ = 0;
    int exitCode_ = 0;
    std::string why_;
};

}  // namespace swarm::launch
