#pragma once
/// What an agent's telemetry reports of the beacons it hears. Pure: no DDS.

#include <cstdint>
#include <map>
#include <unordered_map>

#include "swarm/core/perception.hpp"

namespace swarm::agent {

/// What this robot's telemetry reports of the beacons: how many reached its controller's perception, their
/// age when they did, and the gaps in each sender's numbering (beacons lost on the link, by the link model or
/// by DDS). A beacon that was never for us (out of range, across a partition) is no gap.
class BeaconCounters {
  public:
    /// The beacons delivered from the robots of one node.
    struct FromNode {
        std::uint64_t received = 0;
        double ageSumMs = 0.0;
        std::uint64_t lost = 0;
    };

    /// A gap in a sender's numbering counts as loss only this soon after we last heard it.
    static constexpr long long kLossWindowTicks = 10;

    /// A beacon delivered at our tick `tick`, our clock reading `nowNs`.
    void delivered(const core::Beacon& b, long long tick, long long nowNs) {
        const double ageMs = static_cast<double>(nowNs - b.stampNs) / 1e6;
        ++received;
        ageSumMs += ageMs;
        FromNode& node = byNode[b.node];
        ++node.received;
        node.ageSumMs += ageMs;
        auto [it, first] = last_.try_emplace(b.from, Seen{b.seq, tick});
        if (first) {
            return;
        }
        // A gap right after hearing the sender is loss; a long silence is the sender having been out of the
        // run, not loss.
        if (b.seq > it->second.seq + 1 && tick - it->second.tick <= kLossWindowTicks) {
            lost += b.seq - it->second.seq - 1;
            node.lost += b.seq - it->second.seq - 1;
        }
        if (b.seq > it->second.seq) {
            it->second = {b.seq, tick};
        }
    }
    /// A beacon that was never on our link: the sender's numbering moves on without a gap.
    void notForUs(const core::Beacon& b, long long tick) {
        Seen& seen = last_[b.from];
        if (b.seq > seen.seq) {
            seen = {b.seq, tick};
        }
    }

    std::uint64_t received = 0;
    double ageSumMs = 0.0;   // latency the delivered beacons had when delivered
    std::uint64_t lost = 0;  // sequence gaps
    std::uint32_t overruns = 0;
    std::map<std::uint32_t, FromNode> byNode;  // by the key of the senders' node (dds::nodeKey)

  private:
    struct Seen {
        std::uint64_t seq = 0;
        long long tick = 0;
    };
    std::unordered_map<std::uint32_t, Seen> last_;  // per sender
};

}  // namespace swarm::agent
