#pragma once
/// Which node (host, or orchestrator node) a robot's process runs on, as beacons carry it: a 32-bit key of
/// the node's name, so that a receiver can count what it hears by the senders' node without a string in
/// every beacon (docs/orchestrators.md, "Beacons between nodes"). Telemetry carries the name itself.

#include <cstdint>
#include <string_view>

namespace swarm::dds {

/// The key of node `name`: FNV-1a over its bytes. Two names that collide would be counted as one node.
constexpr std::uint32_t nodeKey(std::string_view name) {
    std::uint32_t hash = 2166136261u;
    for (const char c : name) {
        hash = (hash ^ static_cast<std::uint8_t>(c)) * 16777619u;
    }
    return hash;
}

/// Whether `name` can name a node: 1 to 64 letters, digits, '.', '_' or '-' (a host name, a Docker Swarm
/// node's hostname), so that it stays one word in the record's events and summaries.
constexpr bool isNodeName(std::string_view name) {
    if (name.empty() || name.size() > 64) {
        return false;
    }
    for (const char c : name) {
        const bool word = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                          c == '.' || c == '_' || c == '-';
        if (!word) {
            return false;
        }
    }
    return true;
}

}  // namespace swarm::dds
