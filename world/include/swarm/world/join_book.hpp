#pragma once
/// The world's record of who has joined the run: ids given to agents that ask for one, ids claimed by
/// agents started with --id, and which of the expected ids are still missing. Pure: no DDS, no clock.

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace swarm::world {

class JoinBook {
  public:
    JoinBook() = default;
    /// The book of a world resumed from its state (world_state.hpp): these joins were answered already.
    explicit JoinBook(const std::map<std::string, std::uint32_t>& idsByToken);

    /// Records a join request from the agent process `token`: the id it was given before if it asks again
    /// (its durable request reaches a restarted world too), else `requestedId` >= 0 claims that id and -1
    /// asks for the lowest free one. Returns the agent's id.
    std::uint32_t join(std::int32_t requestedId, const std::string& token);

    std::size_t joinedCount() const { return joined_.size(); }
    /// The ids in 0..expected-1 that have not joined, in ascending order.
    std::vector<std::uint32_t> missing(int expected) const;
    /// Every join answered: token -> id.
    const std::map<std::string, std::uint32_t>& idsByToken() const { return idsByToken_; }

  private:
    std::set<std::uint32_t> joined_;
    std::map<std::string, std::uint32_t> idsByToken_;
    std::uint32_t nextFreeId_ = 0;
};

/// How long the world waits for every expected agent before giving up: discovery takes longer the more
/// participants there are (docs/dds.md, Scale), so 20 s plus 0.1 s per agent.
double defaultJoinTimeoutSeconds(int agents);

/// "3, 17, 42" (at most `limit` ids, then "and N more").
std::string listIds(const std::vector<std::uint32_t>& ids, std::size_t limit = 20);

}  // namespace swarm::world
