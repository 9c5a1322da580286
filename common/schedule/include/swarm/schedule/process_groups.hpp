#pragma once
/// Which robots share an agent process (docs/design-shared-processes.md). Pure.

#include <cstdint>
#include <span>
#include <vector>

#include "swarm/core/area_grid.hpp"

namespace swarm::schedule {

/// Robot ids (indexes into `starts`, their start positions in cells) cut into groups of `perGroup`, the last
/// one smaller when the count does not divide: robots that start near each other share a group, so that a
/// process's robots read few beacon cells between them. Ids are ordered along a Hilbert curve over the map's
/// cells, which keeps neighbours on the curve neighbours on the map; each group lists its ids ascending.
/// `perGroup` >= 1.
std::vector<std::vector<std::uint32_t>> groupsByStart(std::span<const core::Vec2> starts, int perGroup);

}  // namespace swarm::schedule
