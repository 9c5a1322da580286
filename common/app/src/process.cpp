#include "swarm/app/process.hpp"

#include <algorithm>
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

void sleepUntil(long long wallNs) {
    using namespace std::chrono;
    // Short slices so that a stop request is seen within 20 ms; the clock is read again after each.
    while (!stopRequested()) {
        const long long left =
            wallNs - duration_cast<nanoseconds>(system_clock::now().time_since_epoch()).count();
        if (left <= 0) {
            return;
        }
        std::this_thread::sleep_for(nanoseconds(std::min<long long>(left, 20'000'000)));
    }
}

}  // namespace swarm::app
