#include "swarm/monitor/node_links.hpp"

#include <algorithm>

#include "swarm/dds/node_key.hpp"

namespace swarm::monitor {

void NodeLinks::place(std::uint32_t id, const std::string& node) {
    const std::string& name = dds::isNodeName(node) ? node : std::string(kUnnamed);
    nodes_[id] = name;
    names_.try_emplace(dds::nodeKey(node), name);
}

const std::string* NodeLinks::nodeOf(std::uint32_t id) const {
    const auto it = nodes_.find(id);
    return it == nodes_.end() ? nullptr : &it->second;
}

const std::string* NodeLinks::nameOf(std::uint32_t key) const {
    const auto it = names_.find(key);
    return it == names_.end() ? nullptr : &it->second;
}

void NodeLinks::count(std::uint32_t receiver, const std::vector<std::uint32_t>& inRange,
                      const std::vector<msg::NodeDelivery>& heardByNode) {
    const std::string* to = nodeOf(receiver);
    if (to == nullptr) {
        return;
    }
    std::map<std::string, std::uint64_t> expected;
    for (const std::uint32_t id : inRange) {
        if (const std::string* from = nodeOf(id)) {
            ++expected[*from];
        }
    }
    for (const auto& [from, should] : expected) {
        std::uint64_t held = 0;
        for (const msg::NodeDelivery& d : heardByNode) {
            const std::string* name = nameOf(d.node());
            held += name != nullptr && *name == from ? d.in_range_fresh() : 0;
        }
        for (std::map<Pair, Count>* counts : {&total_, &window_}) {
            Count& c = (*counts)[{from, *to}];
            c.expected += should;
            c.heard += std::min(held, should);
        }
    }
}

std::vector<NodeLinks::Change> NodeLinks::judge() {
    std::vector<Change> changes;
    for (const auto& [pair, c] : window_) {
        if (c.expected < kJudgedFrom) {
            continue;
        }
        const double delivery = static_cast<double>(c.heard) / static_cast<double>(c.expected);
        bool& cut = cut_[pair];
        if (!cut && delivery < kCutBelow) {
            cut = true;
            changes.push_back({pair, true, delivery});
        } else if (cut && delivery >= kHeardFrom) {
            cut = false;
            changes.push_back({pair, false, delivery});
        }
    }
    window_.clear();
    return changes;
}

std::map<std::string, std::vector<std::uint32_t>> NodeLinks::robotsByNode() const {
    std::map<std::string, std::vector<std::uint32_t>> byNode;
    for (const auto& [id, node] : nodes_) {
        byNode[node].push_back(id);
    }
    return byNode;
}

}  // namespace swarm::monitor
