#include "swarm/app/process.hpp"

#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <ctime>

namespace swarm::app {
namespace {
std::atomic<bool> gStop{false};
extern "C" void onStopSignal(int) {
    gStop.store(true);
}
}  // namespace

void installStopHandlers() {
    struct sigaction action {};
    action.sa_handler = onStopSignal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

bool stopRequested() {
    return gStop.load();
}
void requestStop() {
    gStop.store(true);
}

std::string hostName() {
    char host[256] = {};
    gethostname(host, sizeof host - 1);
    return host;
}

long long wallClockNs() {
    timespec now{};
    clock_gettime(CLOCK_REALTIME, &now);
    return now.tv_sec * 1'000'000'000LL + now.tv_nsec;
}

void sleepUntil(long long wallNs) {
    // One absolute sleep per slice: a process that waits for its next tick wakes once, at the tick.
    // Slices of at most 100 ms bound how late a stop request is seen when the signal went to one of the
    // middleware's threads (a signal to this thread ends the sleep at once).
    constexpr long long kSliceNs = 100'000'000;
    while (!stopRequested()) {
        const long long nowNs = wallClockNs();
        if (nowNs >= wallNs) {
            return;
        }
        const long long untilNs = std::min(wallNs, nowNs + kSliceNs);
        const timespec until{static_cast<time_t>(untilNs / 1'000'000'000LL),
                             static_cast<long>(untilNs % 1'000'000'000LL)};
        clock_nanosleep(CLOCK_REALTIME, TIMER_ABSTIME, &until, nullptr);
    }
}

}  // namespace swarm::app
