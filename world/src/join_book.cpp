#include "swarm/world/join_book.hpp"

#include <algorithm>

namespace swarm::world {

JoinBook::JoinBook(const std::vector<Grant>& granted) {
    for (const Grant& g : granted) {
        grant(g.id, g.token, g.participant);
    }
}

JoinBook::Answer JoinBook::ask(std::int32_t requestedId, const std::string& token, const dds::SenderKey& from,
                               const dds::Presence& presence, std::optional<std::uint32_t> robots) {
    const std::uint32_t id = idFor(requestedId, token);
    if (robots && requestedId < 0 && id >= *robots && idsByToken_.count(token) == 0) {
        return NoneFree{*robots};
    }
    if (const auto held = holders_.find(id); held != holders_.end() && held->second.participant != from &&
                                             presence.isHere(held->second.participant)) {
        std::erase_if(waiting_, [&token](const Request& r) { return r.token == token; });  // asked again
        waiting_.push_back({requestedId, token, from});
        return Held{id, held->second.participant};
    }
    return grant(id, token, from);
}

bool JoinBook::update(const std::string& token, const dds::SenderKey& from,
                      const StartHearingReport& report) {
    const auto known = idsByToken_.find(token);
    if (known == idsByToken_.end() || holders_.at(known->second).participant != from) {
        return false;
    }
    hearing_[known->second] = report;
    return true;
}

std::vector<Grant> JoinBook::grantFreed(const dds::Presence& presence) {
    std::vector<Grant> freed;
    for (auto it = waiting_.begin(); it != waiting_.end();) {
        const std::uint32_t id = idFor(it->requestedId, it->token);
        const auto held = holders_.find(id);
        if (held != holders_.end() && held->second.participant != it->from &&
            presence.isHere(held->second.participant)) {
            ++it;
            continue;
        }
        freed.push_back(grant(id, it->token, it->from));
        it = waiting_.erase(it);
    }
    return freed;
}

std::uint32_t JoinBook::idFor(std::int32_t requestedId, const std::string& token) {
    if (const auto known = idsByToken_.find(token); known != idsByToken_.end()) {
        return known->second;
    }
    if (requestedId >= 0) {
        return static_cast<std::uint32_t>(requestedId);
    }
    while (holders_.count(nextFreeId_) > 0) {
        ++nextFreeId_;
    }
    return nextFreeId_;
}

Grant JoinBook::grant(std::uint32_t id, const std::string& token, const dds::SenderKey& from) {
    if (const auto previous = holders_.find(id); previous != holders_.end()) {
        idsByToken_.erase(previous->second.token);  // the process that held it has gone
    }
    Grant g{token, id, from};
    holders_[id] = g;
    hearing_[id] = {};  // a new process: what the last one heard is not what this one hears
    idsByToken_[token] = id;
    return g;
}

std::optional<dds::SampleFault> JoinBook::speaksFor(std::uint32_t id, const dds::SenderKey& sender) const {
    const auto held = holders_.find(id);
    if (held == holders_.end()) {
        return dds::SampleFault::UnknownId;
    }
    if (held->second.participant != sender) {
        return dds::SampleFault::Impersonation;
    }
    return std::nullopt;
}

std::vector<std::uint32_t> JoinBook::missing(int expected) const {
    std::vector<std::uint32_t> ids;
    for (std::uint32_t id = 0; id < static_cast<std::uint32_t>(expected); ++id) {
        if (holders_.count(id) == 0) {
            ids.push_back(id);
        }
    }
    return ids;
}

std::vector<Grant> JoinBook::granted() const {
    std::vector<Grant> all;
    for (const auto& [id, g] : holders_) {
        all.push_back(g);
    }
    return all;
}

std::string listOf(const std::vector<std::string>& items, std::size_t limit) {
    std::string text;
    for (std::size_t i = 0; i < items.size() && i < limit; ++i) {
        text += (i > 0 ? ", " : "") + items[i];
    }
    if (items.size() > limit) {
        text += " and " + std::to_string(items.size() - limit) + " more";
    }
    return text;
}

std::string listIds(const std::vector<std::uint32_t>& ids, std::size_t limit) {
    std::vector<std::string> items;
    items.reserve(ids.size());
    for (const std::uint32_t id : ids) {
        items.push_back(std::to_string(id));
    }
    return listOf(items, limit);
}

std::size_t JoinBook::readyCount(bool monitorMustHear) const {
    return static_cast<std::size_t>(std::count_if(
        hearing_.begin(), hearing_.end(), [&](const auto& h) { return h.second.ready(monitorMustHear); }));
}

std::string JoinBook::notReady(bool monitorMustHear, std::size_t limit) const {
    std::vector<std::string> items;
    for (const auto& [id, report] : hearing_) {
        if (report.ready(monitorMustHear)) {
            continue;
        }
        std::string why = report.neighbours < 0 ? "start not known yet"
                          : !report.hearsAll()  ? "hears " + std::to_string(report.heard) + " of " +
                                                     std::to_string(report.neighbours)
                                               : "not heard by the monitor";
        items.push_back(std::to_string(id) + " (" + why + ")");
    }
    return listOf(items, limit);
}

}  // namespace swarm::world
