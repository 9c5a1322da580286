#pragma once
/// When a participant on discovery servers makes itself again (docs/orchestrators.md, "A cut between nodes"):
/// one rule for the monitor and for the agents.

#include <cstddef>
#include <cstdint>
#include <set>

namespace swarm::dds {

/// How long robots lost to silence may stay unheard before a participant on discovery servers is made again:
/// a robot that was only silent for a moment, or a restarted agent, is heard again well within it.
inline constexpr long long kRediscoveryWaitNs = 5'000'000'000;

/// A server that lost a participant to its lease, through a cut between them, disposes it to every client,
/// and Fast DDS 2.9.1's clients drop it although the other server still has it; after the heal that server
/// may never announce some of them again (races fixed upstream in 2.14.5 / 3.2.3). A new participant is sent
/// everything each server knows. So robots lost to silence and not heard again within `waitNs` of the first
/// of them call for a new participant, once: robots that do not come back after it, as a killed node's, call
/// for no other.
class RediscoveryRule {
  public:
    explicit RediscoveryRule(long long waitNs = kRediscoveryWaitNs) : waitNs_(waitNs) {}
    /// Robot `id` fell silent at `nowNs`.
    void lost(std::uint32_t id, long long nowNs);
    /// Robot `id` was heard again.
    void heard(std::uint32_t id);
    /// True once it is time (the robots waited for are then the new participant's to hear again).
    bool due(long long nowNs);
    /// How many robots it waits for.
    std::size_t waiting() const { return waiting_.size(); }

  private:
    long long waitNs_;
    std::set<std::uint32_t> waiting_;
    long long sinceNs_ = 0;  ///< when the first of them fell silent
};

}  // namespace swarm::dds
