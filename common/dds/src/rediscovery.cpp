#include "swarm/dds/rediscovery.hpp"

namespace swarm::dds {

void RediscoveryRule::lost(std::uint32_t id, long long nowNs) {
    if (waiting_.empty()) {
        sinceNs_ = nowNs;
    }
    waiting_.insert(id);
}

void RediscoveryRule::heard(std::uint32_t id) {
    waiting_.erase(id);
}

bool RediscoveryRule::due(long long nowNs) {
    if (waiting_.empty() || nowNs - sinceNs_ < waitNs_) {
        return false;
    }
    waiting_.clear();
    return true;
}

}  // namespace swarm::dds
