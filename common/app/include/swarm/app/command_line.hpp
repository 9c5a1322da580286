#pragma once
/// Reading a program's command line, the same way in every swarm-dvf program.

#include <CLI/CLI.hpp>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <utility>

#include "swarm/app/exit_code.hpp"
#include "swarm/core/controllers.hpp"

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

/// The finite number `text` starts with and the rest of `text` after it; nothing when it starts with none
/// ("nan", "inf" and a number past the largest double are none here).
inline std::optional<std::pair<double, std::string>> leadingFiniteNumber(const std::string& text) {
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || !std::isfinite(value)) {
        return std::nullopt;
    }
    return std::pair{value, std::string(end)};
}

/// A finite number from `lowest` (or above it, when `aboveLowest`) to `highest`, refused with "TEXT is not
/// WHAT". CLI11's PositiveNumber and Range let "nan" through (every comparison with it is false: a run
/// started with `--max-seconds nan`), and they word a refusal as a range up to 1.8e308.
inline CLI::Validator finiteNumber(double lowest, bool aboveLowest, double highest, const std::string& what) {
    return CLI::Validator(
        [=](std::string& text) -> std::string {
            const auto number = leadingFiniteNumber(text);
            const bool inRange = number && number->second.empty() &&
                                 (aboveLowest ? number->first > lowest : number->first >= lowest) &&
                                 number->first <= highest;
            return inRange ? std::string() : text + " is not " + what;
        },
        what, "");
}

inline CLI::Validator positiveNumber() {
    return finiteNumber(0, true, DBL_MAX, "a finite number above 0");
}

inline CLI::Validator nonNegativeNumber() {
    return finiteNumber(0, false, DBL_MAX, "a finite number >= 0");
}

inline CLI::Validator numberFromTo(double lowest, double highest) {
    const auto shortest = [](double v) {
        char text[32];
        std::snprintf(text, sizeof text, "%g", v);
        return std::string(text);
    };
    return finiteNumber(lowest, false, highest,
                        "a number from " + shortest(lowest) + " to " + shortest(highest));
}

/// Digits only, within 64 bits: CLI11 read "-1" into an unsigned value as its largest, so `--seed -1` meant
/// seed 2^64 - 1, and a number past 2^64 - 1 as 2^64 - 1.
inline CLI::Validator wholeNumber() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            std::uint64_t value = 0;
            const char* end = text.data() + text.size();
            const auto [stop, error] = std::from_chars(text.data(), end, value);
            const bool whole = !text.empty() && error == std::errc() && stop == end;
            return whole ? std::string() : text + " is not a whole number from 0 to 18446744073709551615";
        },
        "0 to 2^64-1", "");
}

/// --controller NAME: the robots run NAME (with its defaults unless the scenario chose it and set them).
/// CLI11 refuses another name with the allowed ones (exit 2).
inline void addControllerFlag(CLI::App& cli, std::optional<std::string>& controller) {
    cli.add_option("--controller", controller, "The robots' controller, replacing the scenario's")
        ->check(CLI::IsMember(core::controllerNames()));
}

}  // namespace swarm::app
