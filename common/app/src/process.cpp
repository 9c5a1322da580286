#include "swarm/app/process.hpp"

#include <chrono>
#include <csignal>
#include <thread>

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

void sleepUntil(long long wallNs, long long maxSleepNs) {
    using namespace std::chrono;
    const long long now = duration_cast<nanoseconds>(system_clock::now().time_since_epoch()).count();
    const long long wait = std::min(wallNs - now, maxSleepNs);
    // Sleep in short slices so that a stop request is seen within 20 ms.
    long long left = wait;
    while (left > 0 && !stopRequested()) {
        const long long slice = std::min<long long>(left, 20'000'000);
        std::this_thread::sleep_for(nanoseconds(slice));
        left -= slice;
    }
}

}  // namespace swarm::app
