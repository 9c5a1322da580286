#include "swarm/cli/kernel_impairment.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>
#include <thread>

#include "swarm/app/process.hpp"
#include "swarm/cli/commands.hpp"
#include "swarm/cli/supervisor.hpp"

namespace swarm::cli {
namespace {

namespace fs = std::filesystem;

// A chain of our own, hooked into INPUT: installed with --noflush, so rules already there stay, and
// removing it removes exactly what we added.
constexpr const char* kChain = "SWARM-IMPAIR";
constexpr int kStopGraceMs = 3000;

std::string decimal(double value) {
    std::ostringstream s;
    s.precision(6);
    s << value;
    return s.str();
}

/// `program` as a path: as given when it has a slash, else the first match on PATH.
std::string findProgram(const std::string& program) {
    if (program.find('/') != std::string::npos) {
        return program;
    }
    const char* path = std::getenv("PATH");
    std::istringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
    for (std::string dir; std::getline(dirs, dir, ':');) {
        const fs::path candidate = fs::path(dir) / program;
        if (access(candidate.c_str(), X_OK) == 0) {
            return candidate.string();
        }
    }
    return "";
}

void removeRules() {
    runTool({"iptables", "-D", "INPUT", "-j", kChain});
    runTool({"iptables", "-F", kChain});
    runTool({"iptables", "-X", kChain});
}

}  // namespace

std::string impairmentRules(const record::KernelImpairment& impairment, const std::string& agentSubnet) {
    std::string rules = std::string("*filter\n:") + kChain + " - [0:0]\n";
    if (impairment.lossProbability > 0) {
        rules += std::string("-A ") + kChain + " -s " + agentSubnet +
                 " -p udp -m statistic --mode random --probability " + decimal(impairment.lossProbability) +
                 " -j DROP\n";
    }
    if (impairment.delays()) {
        rules += std::string("-A ") + kChain + " -s " + agentSubnet + " -p udp -j NFQUEUE --queue-num " +
                 std::to_string(kDelayQueue) + "\n";
    }
    rules += std::string("-A INPUT -j ") + kChain + "\nCOMMIT\n";
    return rules;
}

std::vector<std::string> delayerCommand(const std::string& binDir, const record::KernelImpairment& impairment,
                                        std::uint64_t seed) {
    return {(fs::path(binDir) / "swarm-netdelay").string(),
            "--queue",
            std::to_string(kDelayQueue),
            "--delay",
            decimal(impairment.delayMs),
            "--jitter",
            decimal(impairment.jitterMs),
            "--seed",
            std::to_string(seed)};
}

ToolResult runTool(const std::vector<std::string>& argv, const std::string& input) {
    int toChild[2];
    int fromChild[2];
    if (pipe(toChild) != 0) {
        return {};
    }
    if (pipe(fromChild) != 0) {
        close(toChild[0]);
        close(toChild[1]);
        return {};
    }
    const pid_t pid = fork();
    if (pid == 0) {
        dup2(toChild[0], STDIN_FILENO);
        dup2(fromChild[1], STDOUT_FILENO);
        dup2(fromChild[1], STDERR_FILENO);
        close(toChild[0]);
        close(toChild[1]);
        close(fromChild[0]);
        close(fromChild[1]);
        std::vector<char*> args;
        for (const std::string& a : argv) {
            args.push_back(const_cast<char*>(a.c_str()));
        }
        args.push_back(nullptr);
        execvp(args[0], args.data());
        std::fprintf(stderr, "%s: not found\n", args[0]);
        _exit(127);
    }
    close(toChild[0]);
    close(fromChild[1]);
    ToolResult result;
    if (pid < 0) {
        close(toChild[1]);
        close(fromChild[0]);
        return result;
    }
    // The tools read all their input before they answer, and inputs are a few kB: no deadlock.
    const auto ignored = write(toChild[1], input.data(), input.size());
    (void)ignored;
    close(toChild[1]);
    char buffer[4096];
    ssize_t n = 0;
    while ((n = read(fromChild[0], buffer, sizeof buffer)) > 0) {
        result.output.append(buffer, static_cast<std::size_t>(n));
    }
    close(fromChild[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    result.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return result;
}

std::string commandLine(const std::vector<std::string>& argv) {
    std::string line;
    for (const std::string& a : argv) {
        line += (line.empty() ? "" : " ") + a;
    }
    return line;
}

int runImpair(const ImpairOptions& options) {
    if (options.command.empty()) {
        std::fprintf(stderr, "swarm impair: give the command to run after `--`\n");
        return kExitBadInput;
    }
    static const std::regex cidr(R"(([0-9]{1,3}\.){3}[0-9]{1,3}/[0-9]{1,2})");
    if (!std::regex_match(options.agentSubnet, cidr)) {
        std::fprintf(stderr, "swarm impair: --from '%s' is not an IPv4 subnet such as 172.28.128.0/17\n",
                     options.agentSubnet.c_str());
        return kExitBadInput;
    }
    std::vector<std::string> command = options.command;
    command[0] = findProgram(command[0]);
    if (command[0].empty()) {
        std::fprintf(stderr, "swarm impair: %s: no such program on PATH\n", options.command[0].c_str());
        return kExitBadInput;
    }
    const record::KernelImpairment& impairment = options.impairment;
    const std::vector<std::string> delayer = delayerCommand(
        fs::read_symlink("/proc/self/exe").parent_path().string(), options.impairment, options.seed);
    if (options.impairment.delays() && access(delayer[0].c_str(), X_OK) != 0) {
        std::fprintf(stderr, "swarm impair: %s is missing: build all targets\n", delayer[0].c_str());
        return kExitFailure;
    }
    const bool impairs = impairment.lossProbability > 0 || impairment.delays();
    if (impairs) {
        removeRules();  // a chain left by an earlier run that was killed
        const std::string rules = impairmentRules(impairment, options.agentSubnet);
        if (const ToolResult r = runTool({"iptables-restore", "--noflush"}, rules); r.status != 0) {
            std::fprintf(stderr,
                         "swarm impair: iptables-restore failed (root with NET_ADMIN needed; in docker: "
                         "cap_add NET_ADMIN): %s\non input:\n%s",
                         r.output.c_str(), rules.c_str());
            return kExitFailure;
        }
        std::printf(
            "swarm impair: UDP from %s: the kernel drops %.1f %% (iptables) and delays %.1f ms ± %.1f ms "
            "(%s)\n",
            options.agentSubnet.c_str(), 100.0 * impairment.lossProbability, impairment.delayMs,
            impairment.jitterMs, impairment.delays() ? "swarm-netdelay, NFQUEUE" : "no delayer");
        std::fflush(stdout);
    }

    app::installStopHandlers();
    Supervisor supervisor(fs::current_path().string());
    int delayerIndex = -1;
    if (impairment.delays()) {
        delayerIndex = supervisor.start("netdelay", delayer, "");
    }
    if (impairment.delays() && delayerIndex < 0) {
        std::fprintf(stderr, "swarm impair: cannot start %s\n", delayer[0].c_str());
        removeRules();
        return kExitFailure;
    }
    const int commandIndex = supervisor.start(fs::path(command[0]).filename().string(), command, "");
    int exitCode = kExitFailure;
    bool delayerDied = false;
    bool stopping = false;
    for (bool done = commandIndex < 0; !done;) {
        for (const int index : supervisor.reap()) {
            const Supervisor::Child& child = supervisor.children()[static_cast<std::size_t>(index)];
            if (index == commandIndex) {
                exitCode = child.status;
                done = true;
            } else if (index == delayerIndex) {
                std::fprintf(stderr, "swarm impair: swarm-netdelay ended with status %d: stopping %s\n",
                             child.status,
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
    supervisor.stopAll(kStopGraceMs);
    if (impairs) {
        removeRules();
    }
    return delayerDied ? kExitFailure : exitCode;
}

}  // namespace swarm::cli
