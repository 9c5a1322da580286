#include "swarm/core/perception.hpp"

namespace swarm::core {

Perception::Perception(std::uint32_t self, const RobotParams& robot, const NoiseParams& noise,
                       const LinkParams& link, const std::vector<Partition>& partitions, double tickMs)
    : self_(self),
      robot_(robot),
      noise_(noise),
      link_(link),
      partitions_(partitions),
      tickMs_(tickMs),
      sigmaCells_(noise.rangeNoiseFactor * robot.perceptionCells) {}

Offered Perception::offer(const Beacon& beacon, const Vec2& position, int now, Rng& rng) {
    if (!inReach(beacon.from, beacon.pos, position, now)) {
        return Offered::NotForUs;
    }
    double delayMs = 0.0;
    if (link_.any()) {
        const auto sent = links_[beacon.from].transmit((beacon.pos - position).norm(), link_, rng);
        if (!sent.delivered) {
            return Offered::Lost;
        }
        delayMs = sent.delayMs;
    }
    inFlight_.push_back({beacon, (beacon.sentTick + 1) * tickMs_ + delayMs});
    return Offered::InFlight;
}

void Perception::perceive(const Vec2& position, int now, Rng& rng, std::vector<Perceived>& out,
                          std::vector<Beacon>* delivered) {
    out.clear();
    silencedInReach_.clear();
    if (delivered != nullptr) {
        delivered->clear();
    }
    // What is due by the start of this tick replaces what we held, unless an older beacon overtook a newer
    // one.
    const double nowMs = now * tickMs_;
    std::size_t kept = 0;
    for (const InFlight& f : inFlight_) {
        if (f.dueMs > nowMs) {
            inFlight_[kept++] = f;
            continue;
        }
        if (delivered != nullptr) {
            delivered->push_back(f.beacon);
        }
        auto [it, fresh] = held_.try_emplace(f.beacon.from, f.beacon);
        if (!fresh && f.beacon.sentTick > it->second.sentTick) {
            it->second = f.beacon;
        }
    }
    inFlight_.resize(kept);
    for (auto it = held_.begin(); it != held_.end();) {
        if (now - 1 - it->second.sentTick > noise_.staleTicks) {
            // Silent for too long: gone (failed, out of range, or cut off).
            const double reachLeft =
                robot_.perceptionCells -
                robot_.speedCellsPerTick * static_cast<double>(now - it->second.sentTick);
            if (reachLeft >= 0 && (it->second.pos - position).squaredNorm() <= reachLeft * reachLeft &&
                !anyCuts(partitions_, now, self_, it->first)) {
                silencedInReach_.push_back(it->first);
            }
            it = held_.erase(it);
        } else {
            sense(it->first, it->second.pos, position, rng, out);
            ++it;
        }
    }
}

}  // namespace swarm::core
