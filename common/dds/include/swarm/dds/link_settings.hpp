#pragma once
/// The link model's settings in and out of the run control message.

#include "swarm/core/link_model.hpp"
#include "swarm_msgs.h"

namespace swarm::dds {

inline msg::LinkSettings toMessage(const core::LinkParams& p) {
    msg::LinkSettings m;
    m.loss(p.lossProbability);
    m.burst_start(p.burstStart);
    m.burst_end(p.burstEnd);
    m.loss_in_burst(p.lossInBurst);
    m.latency_ms(p.latencyMs);
    m.jitter_ms(p.jitterMs);
    m.range_cells(p.rangeCells);
    m.range_softness_cells(p.rangeSoftnessCells);
    return m;
}

inline core::LinkParams fromMessage(const msg::LinkSettings& m) {
    core::LinkParams p;
    p.lossProbability = m.loss();
    p.burstStart = m.burst_start();
    p.burstEnd = m.burst_end();
    p.lossInBurst = m.loss_in_burst();
    p.latencyMs = m.latency_ms();
    p.jitterMs = m.jitter_ms();
    p.rangeCells = m.range_cells();
    p.rangeSoftnessCells = m.range_softness_cells();
    return p;
}

}  // namespace swarm::dds
