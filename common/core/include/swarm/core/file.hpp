#pragma once
/// Reading the files a user names (scenarios, maps, run records), the one way every layer does it.

#include <cstddef>
#include <string>

#include "swarm/core/result.hpp"

namespace swarm::core {

/// Largest input file read, in bytes: far above any scenario, map (4096 x 4096 as text) or record.
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{1} << 30;

/// The whole content of the regular file at `path`. Fails with "PATH: what is wrong" when it is missing,
/// unreadable, a directory, a device or pipe (which could block for ever), or larger than
/// kMaxInputFileBytes. `what` names the file's role in the message ("the scenario file").
Result<std::string> readInputFile(const std::string& path, const std::string& what);

}  // namespace swarm::core
