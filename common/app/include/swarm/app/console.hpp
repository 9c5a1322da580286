#pragma once
/// What the `swarm` commands tell the user, one line at a time and flushed at once (the children of a run
/// write to the same terminal): what is happening on standard output, refusals and failures on standard
/// error. The daemons log through spdlog; their few lines for the user (the monitor's end of run, the
/// dashboard's address) come this way too.

#include <string>

namespace swarm::app {

/// A line on standard output.
void tell(const std::string& line);
/// A line on standard error.
void complain(const std::string& line);
/// printf-style text on standard output, as given (newlines included).
void tellf(const char* format, ...) __attribute__((format(printf, 1, 2)));
/// printf-style text on standard error, as given.
void complainf(const char* format, ...) __attribute__((format(printf, 1, 2)));

}  // namespace swarm::app
