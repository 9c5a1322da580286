#pragma once
/// Reading a program's command line, the same way in every swarm-dvf program.

#include <CLI/CLI.hpp>
#include <optional>

#include "swarm/app/exit_code.hpp"

namespace swarm::app {

/// Parses `argv` into `cli`: nullopt to go on, else the exit status to end with, CLI11's message printed:
/// kExitOk after --help, kExitBadInput for a flag or value it refused (not CLI11's own codes).
inline std::optional<int> parseCommandLine(CLI::App& cli, int argc, char** argv) {
    try {
        cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return cli.exit(e) == 0 ? kExitOk : kExitBadInput;
    }
    return std::nullopt;
}

}  // namespace swarm::app
