#pragma once
/// The time and the stop request a daemon's session runs by: in the process, the wall clock and the stop
/// signals; in a unit test, a clock the test moves, so that a session runs in milliseconds without
/// processes.

namespace swarm::app {

class SessionClock {
  public:
    virtual ~SessionClock() = default;
    /// Now, in ns since the epoch (the clock the processes stamp their samples by).
    virtual long long nowNs() const = 0;
    /// Returns at `ns`, or earlier on a stop request.
    virtual void sleepUntil(long long ns) = 0;
    /// Returns at `ns`, stop request or not: time for what was sent to reach everyone before the end.
    virtual void lingerUntil(long long ns) = 0;
    virtual bool stopRequested() const = 0;
};

/// CLOCK_REALTIME, and the flag of installStopHandlers (process.hpp).
class WallClock final : public SessionClock {
  public:
    long long nowNs() const override;
    void sleepUntil(long long ns) override;
    void lingerUntil(long long ns) override;
    bool stopRequested() const override;
};

}  // namespace swarm::app
