#include "swarm/netlab/delay_line.hpp"

#include <algorithm>

namespace swarm::netlab {

DelayLine::DelayLine(double delayMs, double jitterMs, std::uint64_t seed) : rng_(seed, 0) {
    params_.latencyMs = delayMs;
    params_.jitterMs = jitterMs;
}

long long DelayLine::hold(int queue, std::uint32_t id, long long nowNs) {
    const double delayMs = link_.transmit(0.0, params_, rng_).delayMs;
    const long long due = nowNs + static_cast<long long>(delayMs * 1e6);
    held_.push({due, order_++, queue, id});
    lastDueNs_ = std::max(lastDueNs_, due);
    delaySumMs_ += delayMs;
    return due;
}

std::optional<long long> DelayLine::nextDueNs() const {
    if (held_.empty()) {
        return std::nullopt;
    }
    return held_.top().dueNs;
}

}  // namespace swarm::netlab
