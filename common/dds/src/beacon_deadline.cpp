#include "swarm/dds/beacon_deadline.hpp"

#include <algorithm>

namespace swarm::dds {

long long silenceDeadlineNs(long long lostAfterNs, long long tickNs, long long sinceStartNs) {
    if (sinceStartNs >= lostAfterNs || tickNs <= 0) {
        return lostAfterNs;
    }
    const long long beacons = std::max(1LL, lostAfterNs / tickNs);
    return std::max(lostAfterNs, beacons * kAssemblyBeaconPeriodNs);
}

}  // namespace swarm::dds
