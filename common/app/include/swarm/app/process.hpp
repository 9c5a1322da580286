#pragma once
/// What every swarm-dvf process needs around its main loop: a stop request from SIGINT/SIGTERM and the
/// run clock.

#include <atomic>
#include <cstdint>
#include <string>

namespace swarm::app {

/// Installs SIGINT and SIGTERM handlers that only set a flag; the main loop polls stopRequested().
void installStopHandlers();
bool stopRequested();
/// Sets the flag from the program itself (same effect as a signal).
void requestStop();

/// Nanoseconds of CLOCK_REALTIME: the clock beacon stamps and the run start use, comparable across the
/// processes and hosts of a run.
long long wallClockNs();

/// Tick k of a run starts at startNs + k * tickNs (CLOCK_REALTIME, shared by every process of the run).
struct RunClock {
    long long startNs = 0;
    long long tickNs = 100'000'000;

    /// The tick running at `nowNs` (negative before the start).
    long long tickAt(long long nowNs) const {
        const long long since = nowNs - startNs;
        return since >= 0 ? since / tickNs : -((-since + tickNs - 1) / tickNs);
    }
    long long tickStartNs(long long tick) const { return startNs + tick * tickNs; }
};

inline double nsToMs(long long ns) {
    return static_cast<double>(ns) / 1e6;
}
inline double nsToSeconds(long long ns) {
    return static_cast<double>(ns) / 1e9;
}

/// This host's name (gethostname; empty if it has none).
std::string hostName();

/// Sleeps until CLOCK_REALTIME reaches `wallNs`, waking early (within 100 ms) on a stop request.
void sleepUntil(long long wallNs);

}  // namespace swarm::app
