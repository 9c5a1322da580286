#pragma once
/// The exit status of every swarm-dvf program, `swarm` and the daemons alike (README, "Exit status").

namespace swarm::app {

enum ExitCode : int {
    kExitOk = 0,        ///< done: the run (or command) ended as it should
    kExitFailure = 1,   ///< failed: something went wrong while running (the message says what)
    kExitBadInput = 2,  ///< bad input: a flag, a file or a value was refused before anything started
    /// swarm-monitor only: the run ended (or the monitor was stopped) before its first tick, so there is
    /// no record and no summary to write.
    kExitNothingRecorded = 3,
};

}  // namespace swarm::app
