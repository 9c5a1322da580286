#include "swarm/netlab/netns_lab.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <csignal>
#include <filesystem>
#include <fstream>

#include "swarm/app/tool.hpp"
#include "swarm/netlab/kernel_impairment.hpp"

namespace swarm::netlab {
namespace {

namespace fs = std::filesystem;

constexpr const char* kNetnsDir = "/run/netns";
constexpr const char* kNamePrefix = "swarm-";
constexpr const char* kBridge = "br0";
constexpr const char* kAgentSubnet = "10.77.128.0/17";

/// Runs a setup step; a failure becomes a message with the command and what it printed.
core::Status step(const std::vector<std::string>& argv, const std::string& input = "") {
    const app::ToolResult r = app::runTool(argv, input);
    if (r.status == 0) {
        return {};
    }
    std::string message = "swarm run --netns: `" + app::commandLine(argv) + "` failed";
    if (!input.empty()) {
        message += " on input:\n" + input;
    }
    if (!r.output.empty()) {
        message += ": " + r.output;
    }
    return core::Error{message};
}

bool deleteNamespace(const std::string& name) {
    return app::runTool({"ip", "netns", "delete", name}).status == 0 ||
           !fs::exists(fs::path(kNetnsDir) / name);
}

}  // namespace

std::string NetnsLab::unavailableReason() {
    if (geteuid() != 0) {
        return "needs root: it creates network namespaces, veth pairs and iptables rules";
    }
    for (const char* tool : {"ip", "iptables-restore"}) {
        if (app::runTool({"sh", "-c", std::string("command -v ") + tool}).status != 0) {
            return std::string("needs `") + tool +
                   "` (Debian: iproute2, iptables; scripts/setup.sh installs them)";
        }
    }
    const std::string probe = kNamePrefix + std::to_string(getpid()) + "-probe";
    const app::ToolResult made = app::runTool({"ip", "netns", "add", probe});
    if (made.status != 0) {
        return "cannot create a network namespace here: " + made.output;
    }
    deleteNamespace(probe);
    return "";
}

bool NetnsLab::kernelHasNetem() {
    const std::string probe = kNamePrefix + std::to_string(getpid()) + "-netem";
    if (app::runTool({"ip", "netns", "add", probe}).status != 0) {
        return false;
    }
    const bool has =
        app::runTool({"ip", "-n", probe, "link", "set", "lo", "up"}).status == 0 &&
        app::runTool({"tc", "-n", probe, "qdisc", "add", "dev", "lo", "root", "netem", "delay", "1ms"})
                .status == 0;
    deleteNamespace(probe);
    return has;
}

int NetnsLab::removeStale() {
    int removed = 0;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(kNetnsDir, ec)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind(kNamePrefix, 0) != 0) {
            continue;
        }
        const std::string rest = name.substr(std::char_traits<char>::length(kNamePrefix));
        const auto dash = rest.find('-');
        const std::string ownerText = rest.substr(0, dash);
        pid_t owner = 0;
        const auto [end, error] =
            std::from_chars(ownerText.data(), ownerText.data() + ownerText.size(), owner);
        if (error != std::errc() || end != ownerText.data() + ownerText.size()) {
            continue;  // not a name this lab gave
        }
        if (owner > 0 && kill(owner, 0) != 0 && errno == ESRCH && deleteNamespace(name)) {
            ++removed;
        }
    }
    return removed;
}

core::Result<std::string> NetnsLab::ensureNeighbourCapacity(int hosts) {
    const std::string dir = "/proc/sys/net/ipv4/neigh/default/";
    const auto readNumber = [](const std::string& path) -> long {
        std::ifstream in(path);
        long value = -1;
        in >> value;
        return value;
    };
    const long cap = readNumber(dir + "gc_thresh3");
    const long soft = readNumber(dir + "gc_thresh2");
    std::ifstream table("/proc/net/arp");
    long inUse = -1;  // the header line
    for (std::string line; std::getline(table, line);) {
        ++inUse;
    }
    // Every host holds an entry for each other host and a few multicast groups; what the host's own
    // namespace (and Docker's) already use stays on top.
    const long needed = static_cast<long>(hosts) * (hosts + 4) + std::max(0L, inUse) + 256;
    if (cap < 0 || cap >= needed) {
        return std::string();
    }
    std::ofstream(dir + "gc_thresh3") << needed;
    std::ofstream(dir + "gc_thresh2") << std::max(soft, needed / 2);
    if (readNumber(dir + "gc_thresh3") != needed) {
        return core::Error{
            "swarm run --netns: net.ipv4.neigh.default.gc_thresh3 is " + std::to_string(cap) +
            ", too small for " + std::to_string(hosts) +
            " hosts, and it cannot be raised here: sysctl -w net.ipv4.neigh.default.gc_thresh3=" +
            std::to_string(needed)};
    }
    return "raised net.ipv4.neigh.default.gc_thresh3 from " + std::to_string(cap) + " to " +
           std::to_string(needed) + " (the kernel's ARP table is shared by every namespace; " +
           std::to_string(hosts) + " hosts need about " + std::to_string(hosts * (hosts + 4)) + " entries)";
}

core::Status NetnsLab::create(NetnsLab& lab, const std::vector<std::string>& infrastructureHosts, int agents,
                              const record::KernelImpairment& impairment) {
    lab.tearDown();
    lab.prefix_ = kNamePrefix + std::to_string(getpid()) + "-";
    lab.infrastructure_ = static_cast<int>(infrastructureHosts.size());
    std::vector<std::string> names = {lab.prefix_ + "hub"};
    for (const std::string& host : infrastructureHosts) {
        names.push_back(lab.prefix_ + host);
    }
    for (int i = 0; i < agents; ++i) {
        names.push_back(lab.prefix_ + "agent-" + std::to_string(i));
    }
    const auto fail = [&lab](core::Status r) {
        lab.tearDown();
        return r;
    };
    // Batches keep the process count low: one `ip` for every namespace, one for every bridge port.
    std::string addAll;
    for (const std::string& n : names) {
        addAll += "netns add " + n + "\n";
    }
    lab.namespaces_ = names;  // from here on, tearDown() removes whatever exists
    if (auto r = step({"ip", "-batch", "-"}, addAll); !r) {
        return fail(r);
    }
    const std::string& hub = names.front();
    std::string ports = "link add " + std::string(kBridge) + " type bridge\nlink set " + kBridge + " up\n";
    for (std::size_t k = 1; k < names.size(); ++k) {
        const std::string port = "v" + std::to_string(k);
        ports += "link add " + port + " type veth peer name eth0 netns " + names[k] + "\n";
        ports += "link set " + port + " master " + kBridge + " up\n";
    }
    if (auto r = step({"ip", "-n", hub, "-batch", "-"}, ports); !r) {
        return fail(r);
    }
    for (std::size_t k = 1; k < names.size(); ++k) {
        const int index = static_cast<int>(k) - 1;
        const std::string address = index < lab.infrastructure_
                                        ? lab.infrastructureAddress(index)
                                        : lab.agentAddress(index - lab.infrastructure_);
        // The multicast route lets SIMPLE discovery leave through eth0 (there is no default route).
        const std::string host = "link set lo up\naddr add " + address + "/16 dev eth0\nlink set eth0 up\n" +
                                 "route add 224.0.0.0/4 dev eth0\n";
        if (auto r = step({"ip", "-n", names[k], "-batch", "-"}, host); !r) {
            return fail(r);
        }
    }
    if (impairment.lossProbability > 0 || impairment.delays()) {
        const std::string rules = impairmentRules(impairment, AgentSource{kAgentSubnet});
        for (int i = 0; i < agents; ++i) {
            const std::string& ns = names[static_cast<std::size_t>(1 + lab.infrastructure_ + i)];
            if (auto r = step({"ip", "netns", "exec", ns, "iptables-restore", "--noflush"}, rules); !r) {
                return fail(r);
            }
        }
    }
    return {};
}

int NetnsLab::tearDown() {
    int left = 0;
    // Hosts first: deleting a host namespace deletes its veth end, and with it the bridge port.
    for (auto it = namespaces_.rbegin(); it != namespaces_.rend(); ++it) {
        left += deleteNamespace(*it) ? 0 : 1;
    }
    namespaces_.clear();
    return left;
}

std::string NetnsLab::infrastructurePath(int index) const {
    return std::string(kNetnsDir) + "/" + namespaces_.at(static_cast<std::size_t>(1 + index));
}

std::string NetnsLab::agentPath(int agent) const {
    return std::string(kNetnsDir) + "/" +
           namespaces_.at(static_cast<std::size_t>(1 + infrastructure_ + agent));
}

std::string NetnsLab::infrastructureAddress(int index) const {
    return "10.77.0." + std::to_string(2 + index);
}

std::string NetnsLab::agentAddress(int agent) const {
    // 250 hosts per /24, so that no address ends in 0 or 255.
    return "10.77." + std::to_string(128 + agent / 250) + "." + std::to_string(1 + agent % 250);
}

std::vector<std::string> NetnsLab::agentPaths() const {
    std::vector<std::string> paths;
    for (std::size_t k = 1 + static_cast<std::size_t>(infrastructure_); k < namespaces_.size(); ++k) {
        paths.push_back(std::string(kNetnsDir) + "/" + namespaces_[k]);
    }
    return paths;
}

}  // namespace swarm::netlab
