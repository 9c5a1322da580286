#pragma once
/// Maps as PGM images (Netpbm P2 text or P5 binary): pixel value 0 = outside the area or obstacle,
/// k >= 1 = inside at density level k. Row 0 of the image is row 0 of the grid (y grows downwards).

#include <string>

#include "swarm/core/area_grid.hpp"
#include "swarm/core/result.hpp"

namespace swarm::core {

/// Largest map side accepted, in cells.
inline constexpr int kMaxMapSide = 4096;

/// Reads a map. Fails with "PATH: what is wrong" on a missing file, a bad header, values above 255,
/// truncated data, a side of 0 or above kMaxMapSide, or a map with no inside cell.
Result<AreaGrid> loadPgm(const std::string& path);
/// The same for a map's bytes; `path` only names it in messages.
Result<AreaGrid> parsePgm(const std::string& data, const std::string& path);

/// Writes a map as a P5 (binary) PGM with maxval = the highest level (at least 1).
Status savePgm(const AreaGrid& grid, const std::string& path);

}  // namespace swarm::core
