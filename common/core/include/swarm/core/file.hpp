#pragma once
/// Reading the files a user names (scenarios, maps, run records), the one way every layer does it; and the
/// state files processes keep to resume after a crash (monitor.state, world.state).

#include <cstddef>
#include <functional>
#include <istream>
#include <map>
#include <optional>
#include <string>

#include "swarm/core/result.hpp"

namespace swarm::core {

/// Largest input file read, in bytes: far above any scenario, map (4096 x 4096 as text) or record.
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{1} << 30;

/// The whole content of the regular file at `path`. Fails with "PATH: what is wrong" when it is missing,
/// unreadable, a directory, a device or pipe (which could block for ever), or larger than
/// kMaxInputFileBytes. `what` names the file's role in the message ("the scenario file").
Result<std::string> readInputFile(const std::string& path, const std::string& what);

/// Replaces the file at `path` with `content` in one step (written beside it, then renamed over it), so that
/// a process killed at any moment leaves the old content or the new; creates the folder. Fails naming the
/// file.
Status replaceFile(const std::string& path, const std::string& content);

/// How one key's value is read from the rest of its line in a state file ("KEY VALUE..."); false when it does
/// not read.
using ValueReader = std::function<bool(std::istream& rest)>;

/// A ValueReader that reads the value into `target`.
template <typename T>
ValueReader into(T& target) {
    return [&target](std::istream& in) { return static_cast<bool>(in >> target); };
}
template <typename T>
ValueReader into(std::optional<T>& target) {
    return [&target](std::istream& in) { return static_cast<bool>(in >> target.emplace()); };
}

/// Reads a state file: its first line must be `format`, every other one "KEY VALUE..." for a KEY of
/// `readers`, which reads the value. False when there is no file. Fails as readInputFile does, on another
/// first line, or naming the line (by its number in the file) whose key is unknown or whose value does not
/// read. `what` names the file's role ("a world state").
Result<bool> readStateFile(const std::string& path, const std::string& format, const std::string& what,
                           const std::map<std::string, ValueReader>& readers);

}  // namespace swarm::core
