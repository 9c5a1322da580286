#include "swarm/core/link_model.hpp"

#include <algorithm>
#include <cmath>

namespace swarm::core {

Link::Outcome Link::transmit(double distanceCells, const LinkParams& p, Rng& rng) {
    // Draws happen in a fixed order whatever the settings, so that changing one knob does not reshuffle
    // the others' random numbers.
    const double stateDraw = rng.uniform01();
    const double burstDraw = rng.uniform01();
    const double lossDraw = rng.uniform01();
    const double rangeDraw = rng.uniform01();
    const double jitterDraw = rng.normal();

    bad_ = bad_ ? stateDraw >= p.burstEnd : stateDraw < p.burstStart;
    Outcome out;
    const bool lostInBurst = bad_ && burstDraw < p.lossInBurst;
    const bool lostAtRandom = lossDraw < p.lossProbability;
    bool outOfRange = false;
    if (p.rangeCells > 0) {
        const double receive = 1.0 / (1.0 + std::exp((distanceCells - p.rangeCells) / p.rangeSoftnessCells));
        outOfRange = rangeDraw >= receive;
    }
    out.delivered = !lostInBurst && !lostAtRandom && !outOfRange;
    out.delayMs = std::max(0.0, p.latencyMs + p.jitterMs * std::clamp(jitterDraw, -kJitterClip, kJitterClip));
    return out;
}

bool Partition::cuts(int tick, std::uint32_t a, std::uint32_t b) const {
    if (!active(tick)) {
        return false;
    }
    const bool aInside = std::binary_search(group.begin(), group.end(), a);
    const bool bInside = std::binary_search(group.begin(), group.end(), b);
    return aInside != bInside;
}

bool anyHeals(const std::vector<Partition>& partitions, int tick) {
    return std::any_of(partitions.begin(), partitions.end(),
                       [&](const Partition& p) { return p.endTick == tick; });
}

}  // namespace swarm::core
