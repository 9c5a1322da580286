#pragma once
/// The agent's "join" part: what it asks the world, and what it waits for before its robot can run. Pure:
/// the world's answers come in as the samples the state intake believed.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "swarm_msgs.h"

namespace swarm::agent {

class JoinStep {
  public:
    /// `token`: unique to this process; `id`: the robot id it was started with (none: ask the world for one);
    /// `giveUpNs`: when to stop waiting and join again as a new participant (docs/security.md).
    JoinStep(std::string token, std::optional<std::uint32_t> id, long long giveUpNs)
        : token_(std::move(token)), id_(id), giveUpNs_(giveUpNs) {}

    /// The request that announces us (and asks for an id when we have none), saying that `heard` of our
    /// `startNeighbours` have been heard (-1: our start is not known yet).
    msg::JoinRequest request(std::int32_t startNeighbours = -1, std::uint32_t heard = 0) const;
    /// The world's assignments believed since the last call: the one for our token gives our id.
    void assigned(const std::vector<msg::Assignment>& believed);

    enum class State {
        Waiting,  ///< the run control, the whole map or our id has not come yet
        Ready,    ///< all three are here: the robot can be built
        RunOver,  ///< the world has stopped the run before we could take part
        GiveUp,   ///< nothing by giveUpNs: join again as a new participant
    };
    State state(const std::optional<msg::RunControl>& control, bool mapComplete, long long nowNs) const;
    /// Our robot id, once we have one.
    std::optional<std::uint32_t> id() const { return id_; }

  private:
    std::string token_;
    std::optional<std::uint32_t> id_;
    long long giveUpNs_;
};

}  // namespace swarm::agent
