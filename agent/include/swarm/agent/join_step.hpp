#pragma once
/// The agent's "join" part: what it asks the world, and what it waits for before its robot can run. Pure:
/// the world's answers come in as the samples the state intake believed.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "swarm_msgs.h"

namespace swarm::agent {

/// How long a secured agent waits for what its handshakes bring (the world's state, the monitor's match, a
/// start neighbour's beacons) before it joins again as a new participant (--rejoin-after, docs/security.md).
/// Each secured participant authenticates with every other, so the wait grows with the handshakes in front
/// of it: the run's robots once their number is known, before that the participants it has discovered (at
/// 50 secured agents those that started last had not had the world's state after 8 s); and it doubles with
/// each attempt, because every new participant costs every other
/// one handshake more: at 50 secured agents a fixed 8 s made them join again 351 to 457 times a run.
struct RejoinPatience {
    static constexpr double kSecondsPerAgent = 0.25;
    double baseSeconds = 0.0;  ///< --rejoin-after
    int attempt = 1;           ///< 1 for the process's first participant

    /// For `peers` participants to authenticate with.
    long long ns(std::size_t peers) const;
};

class JoinStep {
  public:
    /// `token`: unique to this process; `id`: the robot id it was started with (none: ask the world for one);
    /// `sinceNs`: when we first asked; `patience`: how long to wait before joining again as a new participant
    /// (none: wait for as long as the process may run).
    JoinStep(std::string token, std::optional<std::uint32_t> id, long long sinceNs,
             std::optional<RejoinPatience> patience)
        : token_(std::move(token)), id_(id), sinceNs_(sinceNs), patience_(patience) {}

    /// The request that announces us (and asks for an id when we have none), saying that `heard` of our
    /// `startNeighbours` have been heard (-1: our start is not known yet).
    msg::JoinRequest request(std::int32_t startNeighbours = -1, std::uint32_t heard = 0) const;
    /// The world's assignments believed since the last call: the one for our token gives our id.
    void assigned(const std::vector<msg::Assignment>& believed);

    enum class State {
        Waiting,  ///< the run control, the whole map or our id has not come yet
        Ready,    ///< all three are here: the robot can be built
        RunOver,  ///< the world has stopped the run before we could take part
        GiveUp,   ///< not all of it within the patience: join again as a new participant
    };
    /// `discovered`: the participants discovery has found so far.
    State state(const std::optional<msg::RunControl>& control, bool mapComplete, long long nowNs,
                std::size_t discovered = 0) const;
    /// Our robot id, once we have one.
    std::optional<std::uint32_t> id() const { return id_; }

  private:
    std::string token_;
    std::optional<std::uint32_t> id_;
    long long sinceNs_;
    std::optional<RejoinPatience> patience_;
};

}  // namespace swarm::agent
