#pragma once
/// The exit status of every swarm-dvf program, `swarm` and the daemons alike (README, "Exit status").

#include <optional>
#include <string>

namespace swarm::app {

enum ExitCode : int {
    kExitOk = 0,        ///< done: the run (or command) ended as it should
    kExitFailure = 1,   ///< failed: something went wrong while running (the message says what)
    kExitBadInput = 2,  ///< bad input: a flag, a file or a value was refused before anything started
    /// swarm-monitor only: the run ended (or the monitor was stopped) before its first tick, so there is
    /// no record and no summary to write.
    kExitNothingRecorded = 3,
};

/// A daemon's step that may end it: nothing (go on), or the exit code to end the process with.
using Stop = std::optional<int>;
/// Logs `why` as an error (spdlog) and says to end with `exitCode`.
Stop stopWith(int exitCode, const std::string& why);

}  // namespace swarm::app
