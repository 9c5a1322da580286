#include "swarm/world/world_state.hpp"

#include <algorithm>
#include <map>
#include <sstream>

#include "swarm/core/file.hpp"

namespace swarm::world {

namespace {
constexpr const char* kFormat = "swarm-world-state 1";

/// A token a line of the state can hold as it is: the agents' own are host:pid:ns. Any participant can send
/// a join, so anything else (spaces, newlines) is not written: that agent would be given a new id by a
/// resumed world.
bool plainToken(const std::string& token) {
    return !token.empty() && token.size() <= 200 &&
           std::all_of(token.begin(), token.end(), [](char c) { return c > ' ' && c < 127; });
}
}  // namespace

bool WorldState::resumableBy(std::uint64_t digest, std::uint64_t runSeed, std::optional<int> runAgents,
                             long long nowNs, long long joinTimeoutNs) const {
    const bool going = startNs > 0 ? nowNs < startNs + static_cast<long long>(maxTicks) * tickNs
                                   : nowNs - savedNs < joinTimeoutNs;
    return digest == scenarioDigest && runSeed == seed && (!runAgents || *runAgents == agents) && going;
}

std::uint64_t digestOf(const std::string& text) {
    std::uint64_t h = 14695981039346656037ULL;
    for (const char c : text) {
        h ^= static_cast<unsigned char>(c);
        h *= 1099511628211ULL;
    }
    return h;
}

core::Status saveWorldState(const WorldState& s, const std::string& path) {
    std::ostringstream out;
    out << kFormat << "\nrun_id " << s.runId << "\nscenario_digest " << s.scenarioDigest << "\nseed "
        << s.seed << "\nagents " << s.agents << "\nstart_ns " << s.startNs << "\nsaved_ns " << s.savedNs
        << "\ntick_ns " << s.tickNs << "\nmax_ticks " << s.maxTicks << "\nincarnation " << s.incarnation
        << "\n";
    for (const Grant& g : s.joins) {
        if (plainToken(g.token)) {
            out << "joined " << g.id << " " << g.token << " " << dds::hexOf(g.participant) << "\n";
        }
    }
    return core::replaceFile(path, out.str());
}

core::Result<std::optional<WorldState>> loadWorldState(const std::string& path) {
    WorldState s;
    const std::map<std::string, core::ValueReader> readers = {
        {"run_id", core::into(s.runId)},
        {"scenario_digest", core::into(s.scenarioDigest)},
        {"seed", core::into(s.seed)},
        {"agents", core::into(s.agents)},
        {"start_ns", core::into(s.startNs)},
        {"saved_ns", core::into(s.savedNs)},
        {"tick_ns", core::into(s.tickNs)},
        {"max_ticks", core::into(s.maxTicks)},
        {"incarnation", core::into(s.incarnation)},
        {"joined",
         [&s](std::istream& in) {
             Grant g;
             std::string participant;
             in >> g.id >> g.token >> participant;
             const auto key = dds::senderKeyFromHex(participant);
             if (!in || !key) {
                 return false;
             }
             g.participant = *key;
             s.joins.push_back(std::move(g));
             return true;
         }},
    };
    const auto present = core::readStateFile(path, kFormat, "a world state", readers);
    if (!present || !present.value()) {
        return present ? core::Result<std::optional<WorldState>>(std::nullopt) : core::Error{present.error()};
    }
    if (s.runId.empty() || s.agents < 0 || s.tickNs <= 0 || s.maxTicks < 0 || s.incarnation < 0) {
        return core::Error{path + ": names no run_id, or a count, tick or limit out of range"};
    }
    return std::optional<WorldState>(std::move(s));
}

}  // namespace swarm::world
