#include "swarm/agent/start_hearing.hpp"

#include <algorithm>

namespace swarm::agent {

StartHearing::StartHearing(std::uint32_t self, const core::Vec2& position, std::span<const core::Vec2> starts,
                           double dMaxCells)
    : self_(self) {
    for (std::uint32_t id = 0; id < starts.size(); ++id) {
        if (id != self && (starts[id] - position).norm() <= dMaxCells) {
            neighbours_.insert(id);
        }
    }
}

void StartHearing::heard(const msg::Beacon& b, const dds::SenderKey& sender) {
    if (neighbours_.count(b.agent_id()) > 0) {
        heardNeighbours_.insert(b.agent_id());
    }
    kept_[b.agent_id()] = {b, sender};
}

std::vector<std::uint32_t> StartHearing::deafTo(const std::map<std::uint32_t, long long>& joinedAtNs,
                                                long long nowNs, long long listeningSinceNs,
                                                long long patienceNs) const {
    std::vector<std::uint32_t> deaf;
    for (const std::uint32_t id : neighbours_) {
        const auto joined = joinedAtNs.find(id);
        if (heardNeighbours_.count(id) > 0 || joined == joinedAtNs.end()) {
            continue;
        }
        const long long patience = id < self_ ? patienceNs : 2 * patienceNs;
        if (nowNs - std::max(joined->second, listeningSinceNs) > patience) {
            deaf.push_back(id);
        }
    }
    return deaf;
}

std::vector<KeptBeacon> StartHearing::takeKept() {
    std::vector<KeptBeacon> kept;
    kept.reserve(kept_.size());
    for (auto& [id, beacon] : kept_) {
        kept.push_back(std::move(beacon));
    }
    kept_.clear();
    return kept;
}

}  // namespace swarm::agent
