#include "swarm/agent/beacon_intake.hpp"

#include <spdlog/spdlog.h>

namespace swarm::agent {

Heard BeaconIntake::screen(const msg::Beacon& b, const dds::SenderKey& sender, long long tick) {
    if (b.agent_id() == self_) {
        return Heard::Own;
    }
    if (const auto fault =
            check_.check({b.agent_id(), b.x(), b.y(), b.vx(), b.vy(), b.tick()}, sender, roster_, tick)) {
        if (refusals_.count(*fault, sender)) {
            spdlog::warn("agent {}: refused a beacon for robot {} from participant {}: {} (counted)", self_,
                         b.agent_id(), dds::hexOf(sender), dds::faultName(*fault));
        }
        return Heard::Refused;
    }
    return Heard::Believed;
}

Heard BeaconIntake::take(const msg::Beacon& b, const dds::SenderKey& sender, long long tick,
                         const core::Vec2& position, core::Rng& rng) {
    if (const Heard screened = screen(b, sender, tick); screened != Heard::Believed) {
        return screened;
    }
    if (auto [newest, first] = newest_.try_emplace(b.agent_id(), Newest{sender, b.seq()}); !first) {
        if (newest->second.sender == sender && b.seq() <= newest->second.seq) {
            return Heard::Repeat;
        }
        newest->second = {sender, b.seq()};
    }
    const core::Beacon beacon{
        b.agent_id(), core::Vec2(b.x(), b.y()), static_cast<int>(b.tick()), b.seq(), b.stamp_ns(), b.node()};
    if (perception_.offer(beacon, position, static_cast<int>(tick), rng) == core::Offered::NotForUs) {
        counters_.notForUs(beacon, tick);
        return Heard::NotForUs;
    }
    return Heard::Offered;
}

}  // namespace swarm::agent
