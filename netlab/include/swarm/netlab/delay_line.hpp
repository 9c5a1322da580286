#pragma once
/// Packets held back for their latency and released when due: what swarm-netdelay does with each
/// packet the kernel queues to it. Each delay is drawn from the link model's latency law (core::Link),
/// so a kernel-level delay and a DDS-path latency with the same settings have the same distribution.

#include <cstdint>
#include <optional>
#include <queue>
#include <vector>

#include "swarm/core/link_model.hpp"
#include "swarm/core/rng.hpp"

namespace swarm::netlab {

class DelayLine {
  public:
    struct Packet {
        long long dueNs = 0;
        std::uint64_t order = 0;  ///< arrival order: equal due times leave in arrival order
        int queue = 0;            ///< which kernel queue (one per network namespace) it came from
        std::uint32_t id = 0;     ///< the kernel's packet id in that queue
    };

    DelayLine(double delayMs, double jitterMs, std::uint64_t seed);

    /// Holds a packet that arrived at `nowNs`; returns when it is due.
    long long hold(int queue, std::uint32_t id, long long nowNs);
    /// Calls release(packet) for every packet due at `nowNs`, earliest first, and forgets them.
    template <typename Release>
    void releaseDue(long long nowNs, Release&& release) {
        while (!held_.empty() && held_.top().dueNs <= nowNs) {
            release(held_.top());
            held_.pop();
        }
    }
    /// Releases everything still held, earliest first (on shutdown).
    template <typename Release>
    void releaseAll(Release&& release) {
        releaseDue(held_.empty() ? 0 : lastDueNs_, release);
    }
    std::optional<long long> nextDueNs() const;
    std::size_t held() const { return held_.size(); }
    /// Sum of the delays given so far, ms, and how many.
    double delaySumMs() const { return delaySumMs_; }
    std::uint64_t packets() const { return order_; }

  private:
    struct Later {
        bool operator()(const Packet& a, const Packet& b) const {
            return a.dueNs != b.dueNs ? a.dueNs > b.dueNs : a.order > b.order;
        }
    };
    core::LinkParams params_;
    core::Link link_;
    core::Rng rng_;
    std::priority_queue<Packet, std::vector<Packet>, Later> held_;
    std::uint64_t order_ = 0;
    long long lastDueNs_ = 0;
    double delaySumMs_ = 0.0;
};

}  // namespace swarm::netlab
