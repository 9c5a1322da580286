#pragma once
/// The hosts of `swarm run --netns`: one Linux network namespace per process, each with one veth
/// interface on a bridge, and kernel-level impairment on the links between agent hosts
/// (docs/network.md). The bridge lives in a namespace of its own, so nothing is added to the host's
/// namespace: Docker's FORWARD DROP policy there does not touch this traffic, and tear-down is deleting
/// the namespaces (with them go their veth ends and iptables rules).
///
/// Addresses: 10.77.0.0/16 on every lab (labs never share a bridge); hosts that are not agents get
/// 10.77.0.x, agents 10.77.128.0/17, so one source match selects "from another agent".

#include <string>
#include <vector>

#include "swarm/core/result.hpp"
#include "swarm/record/run_record.hpp"

namespace swarm::netlab {

class NetnsLab {
  public:
    /// Why labs cannot be made here (not root, a tool missing, namespaces refused), or an empty string.
    static std::string unavailableReason();
    /// Whether the kernel has tc's netem qdisc (tried on a scratch namespace's loopback).
    static bool kernelHasNetem();
    /// Deletes the namespaces of labs whose `swarm` process is gone (a crash or SIGKILL); returns how many.
    static int removeStale();
    /// The kernel's ARP table is one for all network namespaces, capped by net.ipv4.neigh.default.gc_thresh3
    /// (1024 by default); `hosts` on one bridge that all talk to each other need about hosts² entries, and
    /// past the cap a host can send nothing at all ("neighbor table overflow"). Raises the cap (and
    /// gc_thresh2) when it is too low for `hosts` plus what is already in use; returns what it did (empty:
    /// nothing was needed), or an error.
    static core::Result<std::string> ensureNeighbourCapacity(int hosts);

    /// Makes the bridge and one host per name ("world", "monitor", then "agent-<i>" for agents).
    /// On failure everything made so far is removed and the message names the command that failed.
    static core::Status create(NetnsLab& lab, const std::vector<std::string>& infrastructureHosts, int agents,
                               const record::KernelImpairment& impairment);

    NetnsLab() = default;
    ~NetnsLab() { tearDown(); }
    NetnsLab(const NetnsLab&) = delete;
    NetnsLab& operator=(const NetnsLab&) = delete;

    /// Deletes every namespace the lab made; returns how many could not be deleted (0 normally).
    int tearDown();

    /// /run/netns/<name> of an infrastructure host (by its index in create()) or of agent i.
    std::string infrastructurePath(int index) const;
    std::string agentPath(int agent) const;
    std::string infrastructureAddress(int index) const;
    std::string agentAddress(int agent) const;
    /// The namespaces of the agents (for swarm-netdelay), as /run/netns paths.
    std::vector<std::string> agentPaths() const;
    /// Every namespace name the lab made, the bridge's first.
    const std::vector<std::string>& namespaces() const { return namespaces_; }

  private:
    std::string prefix_;                   // "swarm-<pid>-"
    std::vector<std::string> namespaces_;  // hub first, then infrastructure, then agents
    int infrastructure_ = 0;
};

}  // namespace swarm::netlab
