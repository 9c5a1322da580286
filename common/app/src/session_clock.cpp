#include "swarm/app/session_clock.hpp"

#include <chrono>
#include <thread>

#include "swarm/app/process.hpp"

namespace swarm::app {

long long WallClock::nowNs() const {
    return app::wallClockNs();
}

void WallClock::sleepUntil(long long ns) {
    app::sleepUntil(ns);
}

void WallClock::lingerUntil(long long ns) {
    while (nowNs() < ns) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
}

bool WallClock::stopRequested() const {
    return app::stopRequested();
}

}  // namespace swarm::app
