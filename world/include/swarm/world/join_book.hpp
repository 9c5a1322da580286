#pragma once
/// The world's record of who has joined the run: ids given to agents that ask for one, ids claimed by
/// agents started with --id, and which of the expected ids are still missing. Pure: no DDS, no clock.

#include <cstdint>
#include <set>
#include <string>
#include <vector>

namespace swarm::world {

class JoinBook {
  public:
    /// Records a join request: `requestedId` >= 0 claims that id, -1 asks for the lowest free one.
    /// Returns the agent's id.
    std::uint32_t join(std::int32_t requestedId);

    std::size_t joinedCount() const { return joined_.size(); }
    /// The ids in 0..expected-1 that have not joined, in ascending order.
    std::vector<std::uint32_t> missing(int expected) const;

  private:
    std::set<std::uint32_t> joined_;
    std::uint32_t nextFreeId_ = 0;
};

/// How long the world waits for every expected agent before giving up: discovery takes longer the more
/// participants there are (docs/dds.md, Scale), so 20 s plus 0.1 s per agent.
double defaultJoinTimeoutSeconds(int agents);

/// "3, 17, 42" (at most `limit` ids, then "and N more").
std::string listIds(const std::vector<std::uint32_t>& ids, std::size_t limit = 20);

}  // namespace swarm::world
