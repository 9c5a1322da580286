#include "swarm/world/pheromone_keeper.hpp"

#include <cmath>

namespace swarm::world {

PheromoneKeeper::PheromoneKeeper(const core::AreaGrid& area, const core::PheromoneParams& params)
    : params_(params), field_(area) {}

std::optional<dds::SampleFault> PheromoneKeeper::offer(std::uint32_t id, long long tick,
                                                       const core::Vec2& pos, long long now) {
    if (!std::isfinite(pos.x()) || !std::isfinite(pos.y())) {
        return dds::SampleFault::NotFinite;
    }
    if (pos.x() < -1.0 || pos.y() < -1.0 || pos.x() > field_.width() + 1.0 ||
        pos.y() > field_.height() + 1.0) {
        return dds::SampleFault::OffMap;
    }
    const auto last = lastTickOf_.find(id);
    if (tick > now || tick <= stepped_ - kLateTicks || (last != lastTickOf_.end() && tick <= last->second)) {
        return dds::SampleFault::BadTick;
    }
    lastTickOf_[id] = tick;
    pending_.push_back({tick, pos});
    return std::nullopt;
}

bool PheromoneKeeper::stepThrough(long long tick, const core::AreaGrid& area) {
    if (tick <= stepped_) {
        return false;
    }
    for (long long t = stepped_ + 1; t <= tick; ++t) {
        std::erase_if(pending_, [&](const Deposit& d) {
            if (d.tick > t) {
                return false;
            }
            late_ += d.tick < t ? 1 : 0;
            field_.deposit(d.pos, params_.depositPerTick, area);
            return true;
        });
        field_.step(params_, area);
    }
    stepped_ = tick;
    return true;
}

}  // namespace swarm::world
