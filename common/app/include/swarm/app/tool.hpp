#pragma once
/// Running a command-line tool (ip, iptables, openssl) and waiting for what it says: the one way the
/// launcher and the network lab call the system's tools.

#include <string>
#include <vector>

namespace swarm::app {

struct ToolResult {
    int status = -1;     ///< exit code, 128 + signal, or -1 when it could not be started
    std::string output;  ///< stdout and stderr together
};

/// Runs a tool found on PATH with `input` on its stdin and waits for it; never throws.
ToolResult runTool(const std::vector<std::string>& argv, const std::string& input = "");

/// argv as one line, for messages.
std::string commandLine(const std::vector<std::string>& argv);

/// `program` as a path: as given when it has a slash, else the first executable match on PATH, else "".
std::string findProgram(const std::string& program);

}  // namespace swarm::app
