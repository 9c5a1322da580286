#include "swarm/world/join_book.hpp"

namespace swarm::world {

JoinBook::JoinBook(const std::map<std::string, std::uint32_t>& idsByToken) : idsByToken_(idsByToken) {
    for (const auto& [token, id] : idsByToken) {
        joined_.insert(id);
    }
}

std::uint32_t JoinBook::join(std::int32_t requestedId, const std::string& token) {
    if (const auto known = idsByToken_.find(token); known != idsByToken_.end()) {
        return known->second;
    }
    std::uint32_t id = 0;
    if (requestedId >= 0) {
        id = static_cast<std::uint32_t>(requestedId);
    } else {
        while (joined_.count(nextFreeId_) > 0) {
            ++nextFreeId_;
        }
        id = nextFreeId_;
    }
    joined_.insert(id);
    idsByToken_[token] = id;
    return id;
}

std::vector<std::uint32_t> JoinBook::missing(int expected) const {
    std::vector<std::uint32_t> ids;
    for (std::uint32_t id = 0; id < static_cast<std::uint32_t>(expected); ++id) {
        if (joined_.count(id) == 0) {
            ids.push_back(id);
        }
    }
    return ids;
}

double defaultJoinTimeoutSeconds(int agents) {
    return 20.0 + 0.1 * agents;
}

std::string listIds(const std::vector<std::uint32_t>& ids, std::size_t limit) {
    std::string text;
    for (std::size_t i = 0; i < ids.size() && i < limit; ++i) {
        text += (i > 0 ? ", " : "") + std::to_string(ids[i]);
    }
    if (ids.size() > limit) {
        text += " and " + std::to_string(ids.size() - limit) + " more";
    }
    return text;
}

}  // namespace swarm::world
