#include "swarm/netlab/kernel_impairment.hpp"

#include <filesystem>
#include <sstream>

#include "swarm/app/tool.hpp"

namespace swarm::netlab {

namespace fs = std::filesystem;
namespace {

// Chains of our own, hooked into INPUT (filter) and OUTPUT (mangle): installed with --noflush, so rules
// already there stay, and removing them removes exactly what we added.
constexpr const char* kChain = "SWARM-IMPAIR";
constexpr const char* kMarkChain = "SWARM-MARK";

std::string decimal(double value) {
    std::ostringstream s;
    s.precision(6);
    s << value;
    return s.str();
}

}  // namespace

void removeImpairment() {
    app::runTool({"iptables", "-D", "INPUT", "-j", kChain});
    app::runTool({"iptables", "-F", kChain});
    app::runTool({"iptables", "-X", kChain});
    app::runTool({"iptables", "-t", "mangle", "-D", "OUTPUT", "-j", kMarkChain});
    app::runTool({"iptables", "-t", "mangle", "-F", kMarkChain});
    app::runTool({"iptables", "-t", "mangle", "-X", kMarkChain});
}

core::Status installImpairment(const record::KernelImpairment& impairment, const AgentSource& source) {
    removeImpairment();  // chains left by an earlier run that was killed
    const std::string rules = impairmentRules(impairment, source);
    if (const app::ToolResult r = app::runTool({"iptables-restore", "--noflush"}, rules); r.status != 0) {
        return core::Error{
            "iptables-restore failed (root with NET_ADMIN needed; in docker: cap_add NET_ADMIN): " +
            r.output + "\non input:\n" + rules};
    }
    return {};
}

std::string impairmentRules(const record::KernelImpairment& impairment, const AgentSource& source) {
    const std::string dscp = std::to_string(kAgentDscp);
    // Never on loopback: a container's resolver (Docker's 127.0.0.11) answers over it.
    const std::string from = source.byMark() ? " ! -i lo -m dscp --dscp " + dscp : " -s " + source.subnet;
    std::string rules;
    if (source.byMark()) {
        rules += std::string("*mangle\n:") + kMarkChain + " - [0:0]\n-A " + kMarkChain +
                 " ! -o lo -p udp -j DSCP --set-dscp " + dscp + "\n-A OUTPUT -j " + kMarkChain + "\nCOMMIT\n";
    }
    rules += std::string("*filter\n:") + kChain + " - [0:0]\n";
    if (impairment.lossProbability > 0) {
        rules += std::string("-A ") + kChain + from + " -p udp -m statistic --mode random --probability " +
                 decimal(impairment.lossProbability) + " -j DROP\n";
    }
    if (impairment.delays()) {
        rules += std::string("-A ") + kChain + from + " -p udp -j NFQUEUE --queue-num " +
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

}  // namespace swarm::netlab
