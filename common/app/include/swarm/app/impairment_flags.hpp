#pragma once
/// The command-line flags of the link model and of the kernel's impairment, shared by `swarm sim`, `swarm
/// run`, swarm-world and swarm-netdelay so that they read the same way everywhere.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "swarm/app/command_line.hpp"
#include "swarm/record/run_record.hpp"

namespace swarm::app {

/// A number followed by an optional unit ("20%", "100ms"): the number and the unit, or a
/// CLI::ValidationError that repeats `text` and shows `example`.
inline std::pair<double, std::string> numberWithUnit(const std::string& text, const std::string& example) {
    auto number = leadingFiniteNumber(text);  // not nan or inf, which no bound after this would refuse
    if (!number) {
        throw CLI::ValidationError(text + ": not a number (give " + example + ")");
    }
    return std::move(*number);
}

/// "20%" or "0.2" → 0.2; throws CLI::ValidationError outside [0, 1] or on junk.
inline double parseProbability(const std::string& text) {
    auto [value, unit] = numberWithUnit(text, "20% or 0.2");
    if (unit == "%") {
        value /= 100.0;
    } else if (!unit.empty()) {
        throw CLI::ValidationError(text + ": not a probability (give 20% or 0.2)");
    }
    if (value < 0 || value > 1) {
        throw CLI::ValidationError(text + ": a probability must be in 0..100%");
    }
    return value;
}

/// "100ms", "0.1s" or "100" (milliseconds) → 100; throws CLI::ValidationError when negative or junk.
inline double parseMilliseconds(const std::string& text) {
    auto [value, unit] = numberWithUnit(text, "100ms, 0.1s or 100");
    if (unit == "s") {
        value *= 1000.0;
    } else if (!unit.empty() && unit != "ms") {
        throw CLI::ValidationError(text + ": not a duration (give 100ms, 0.1s or 100)");
    }
    if (value < 0) {
        throw CLI::ValidationError(text + ": a duration must be >= 0");
    }
    return value;
}

/// --loss, --latency and --jitter: the link model's main knobs, written into the given optionals (the
/// scenario overrides' fields) and replacing the scenario's `link` values.
inline void addLinkFlags(CLI::App& cli, std::optional<double>& loss, std::optional<double>& latencyMs,
                         std::optional<double>& jitterMs) {
    cli.add_option_function<std::string>(
        "--loss", [&loss](const std::string& v) { loss = parseProbability(v); },
        "Beacon loss per link, e.g. 20% or 0.2");
    cli.add_option_function<std::string>(
        "--latency", [&latencyMs](const std::string& v) { latencyMs = parseMilliseconds(v); },
        "Beacon latency, e.g. 100ms");
    cli.add_option_function<std::string>(
        "--jitter", [&jitterMs](const std::string& v) { jitterMs = parseMilliseconds(v); },
        "Latency jitter (standard deviation), e.g. 20ms");
}

/// The same three settings as arguments for another process's command line.
inline std::vector<std::string> linkArguments(const std::optional<double>& loss,
                                              const std::optional<double>& latencyMs,
                                              const std::optional<double>& jitterMs) {
    std::vector<std::string> args;
    if (loss)
        args.insert(args.end(), {"--loss", std::to_string(*loss)});
    if (latencyMs)
        args.insert(args.end(), {"--latency", std::to_string(*latencyMs)});
    if (jitterMs)
        args.insert(args.end(), {"--jitter", std::to_string(*jitterMs)});
    return args;
}

/// --kernel-loss, --kernel-delay and --kernel-jitter: packet impairment between agent hosts, done by the
/// kernel in `swarm run --netns` (and recorded by the monitor). Returns the options, so that callers
/// can say which other flags they need.
inline std::vector<CLI::Option*> addKernelImpairmentFlags(CLI::App& cli, record::KernelImpairment& kernel) {
    return {
        cli.add_option_function<std::string>(
            "--kernel-loss",
            [&kernel](const std::string& v) { kernel.lossProbability = parseProbability(v); },
            "Packet loss between agent hosts in the kernel (iptables random drop), e.g. 20%"),
        cli.add_option_function<std::string>(
            "--kernel-delay", [&kernel](const std::string& v) { kernel.delayMs = parseMilliseconds(v); },
            "Packet delay between agent hosts in the kernel (NFQUEUE), e.g. 100ms"),
        cli.add_option_function<std::string>(
            "--kernel-jitter", [&kernel](const std::string& v) { kernel.jitterMs = parseMilliseconds(v); },
            "Jitter (standard deviation) of that delay, e.g. 20ms")};
}

/// The same settings as arguments for another process's command line.
inline std::vector<std::string> kernelImpairmentArguments(const record::KernelImpairment& kernel) {
    return {"--kernel-loss",   std::to_string(kernel.lossProbability),
            "--kernel-delay",  std::to_string(kernel.delayMs),
            "--kernel-jitter", std::to_string(kernel.jitterMs)};
}

}  // namespace swarm::app
