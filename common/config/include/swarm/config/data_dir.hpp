#pragma once
/// Where the shipped maps/ and scenarios/ are, and a scenario named by the user as a file.

#include <string>

namespace swarm::config {

/// $SWARM_DATA_DIR when set, else the source tree the programs were built from.
std::string dataDir();

/// A scenario argument as a file: an existing path is used as is; otherwise a built-in name such
/// as "circle" or "paper/p01" resolves to DATA/scenarios/NAME.textproto (and is returned unchanged when
/// there is no such file, for the loader to name in its message).
std::string resolveScenarioPath(const std::string& scenario);

}  // namespace swarm::config
