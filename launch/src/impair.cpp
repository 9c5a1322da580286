#include "swarm/launch/impair.hpp"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <thread>

#include "swarm/app/console.hpp"
#include "swarm/app/exit_code.hpp"
#include "swarm/app/process.hpp"
#include "swarm/app/tool.hpp"
#include "swarm/launch/supervisor.hpp"
#include "swarm/netlab/kernel_impairment.hpp"

namespace swarm::launch {
namespace {

namespace fs = std::filesystem;

constexpr int kStopGraceMs = 3000;

/// Runs `command`, after `delayer` when there is one, until the command ends, a stop is requested or the
/// delayer dies (then the command is stopped); returns the command's exit status, or failure.
int superviseCommand(Supervisor& supervisor, const std::vector<std::string>* delayer,
                     const std::vector<std::string>& command) {
    int delayerIndex = -1;
    if (delayer != nullptr) {
        auto started = supervisor.start("netdelay", *delayer, "");
        if (!started) {
            app::complainf("swarm impair: %s\n", started.error().c_str());
            return app::kExitFailure;
        }
        delayerIndex = started.value();
    }
    auto started = supervisor.start(fs::path(command[0]).filename().string(), command, "");
    if (!started) {
        app::complainf("swarm impair: %s\n", started.error().c_str());
        return app::kExitFailure;
    }
    const int commandIndex = started.value();
    int exitCode = app::kExitFailure;
    bool delayerDied = false;
    bool stopping = false;
    for (bool done = false; !done;) {
        for (const int index : supervisor.reap()) {
            const Supervisor::Child& child = supervisor.children()[static_cast<std::size_t>(index)];
            if (index == commandIndex) {
                exitCode = child.status;
                done = true;
            } else if (index == delayerIndex) {
                app::complainf("swarm impair: swarm-netdelay ended with %s: stopping %s\n",
                               howItEnded(child).c_str(),
                               supervisor.children()[static_cast<std::size_t>(commandIndex)].name.c_str());
                delayerDied = true;
            }
        }
        if ((app::stopRequested() || delayerDied) && !stopping) {
            supervisor.signal(commandIndex, SIGTERM);
            stopping = true;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return delayerDied ? app::kExitFailure : exitCode;
}

}  // namespace

int runImpair(const ImpairOptions& options) {
    if (options.command.empty()) {
        app::complainf("swarm impair: give the command to run after `--`\n");
        return app::kExitBadInput;
    }
    static const std::regex cidr(R"(([0-9]{1,3}\.){3}[0-9]{1,3}/[0-9]{1,2})");
    if (!options.from.byMark() && !std::regex_match(options.from.subnet, cidr)) {
        app::complainf("swarm impair: --from '%s' is not an IPv4 subnet such as 172.28.128.0/17\n",
                       options.from.subnet.c_str());
        return app::kExitBadInput;
    }
    std::vector<std::string> command = options.command;
    command[0] = app::findProgram(command[0]);
    if (command[0].empty()) {
        app::complainf("swarm impair: %s: no such program on PATH\n", options.command[0].c_str());
        return app::kExitBadInput;
    }
    const record::KernelImpairment& impairment = options.impairment;
    const std::vector<std::string> delayer = netlab::delayerCommand(
        fs::read_symlink("/proc/self/exe").parent_path().string(), options.impairment, options.seed);
    if (options.impairment.delays() && access(delayer[0].c_str(), X_OK) != 0) {
        app::complainf("swarm impair: %s is missing: build all targets\n", delayer[0].c_str());
        return app::kExitFailure;
    }
    // By mark, the rules go in even with nothing to impair here: the mark is what tells other agents' hosts
    // that this one is an agent.
    const bool impairs = impairment.lossProbability > 0 || impairment.delays() || options.from.byMark();
    if (impairs) {
        if (auto installed = netlab::installImpairment(impairment, options.from); !installed) {
            app::complainf("swarm impair: %s", installed.error().c_str());
            return app::kExitFailure;
        }
        app::tellf(
            "swarm impair: UDP from %s: the kernel drops %.1f %% (iptables) and delays %.1f ms ± %.1f ms "
            "(%s)\n",
            options.from.byMark()
                ? ("the agents (DSCP " + std::to_string(netlab::kAgentDscp) + ", set here too)").c_str()
                : options.from.subnet.c_str(),
            100.0 * impairment.lossProbability, impairment.delayMs, impairment.jitterMs,
            impairment.delays() ? "swarm-netdelay, NFQUEUE" : "no delayer");
    }

    app::installStopHandlers();
    Supervisor supervisor(fs::current_path().string());
    const int exitCode = superviseCommand(supervisor, impairment.delays() ? &delayer : nullptr, command);
    supervisor.stopAll(kStopGraceMs);
    if (impairs) {
        netlab::removeImpairment();
    }
    return exitCode;
}

}  // namespace swarm::launch
