#pragma once
/// What a world must keep to resume its run after a crash (docs/dds.md, "When a process dies"): the run's
/// name and clock and who joined as which robot, through which participant. The area, the failures and the
/// world's random stream are not kept: they are a pure function of the scenario, the seed and the tick, and
/// are replayed. Pure file I/O: no DDS.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "swarm/core/result.hpp"
#include "swarm/world/join_book.hpp"

namespace swarm::world {

struct WorldState {
    std::string runId;
    std::uint64_t scenarioDigest = 0;  ///< of the scenario text: a state is resumed only by the same scenario
    std::uint64_t seed = 0;
    int agents = 0;
    long long startNs = 0;  ///< tick 0's wall-clock start; 0 while the swarm is assembling
    long long savedNs = 0;  ///< when this was written
    long long tickNs = 0;
    int maxTicks = 0;
    std::vector<Grant> joins;  ///< every join in force
    int incarnation = 0;       ///< which world of the run wrote it: 0 the first, k its k-th restart

    /// Whether a world started with `digest`, `seed` and `agents` at `nowNs` resumes this run: the same
    /// scenario and seed (and count, when `agents` is known), and a run that could still be going: its clock
    /// short of max_ticks, or, still assembling, saved less than `joinTimeoutNs` ago (a world would have
    /// given up on it by then).
    bool resumableBy(std::uint64_t digest, std::uint64_t seed, std::optional<int> agents, long long nowNs,
                     long long joinTimeoutNs) const;
};

/// FNV-1a of `text`: the same on every build and host (std::hash is not).
std::uint64_t digestOf(const std::string& text);

/// Replaces the file at `path` in one step (write beside it, then rename); creates its folder.
core::Status saveWorldState(const WorldState& state, const std::string& path);
/// The state at `path`; nullopt when there is none; an error naming the line that is malformed.
core::Result<std::optional<WorldState>> loadWorldState(const std::string& path);

}  // namespace swarm::world
