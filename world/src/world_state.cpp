#include "swarm/world/world_state.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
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

core::Result<bool> saveWorldState(const WorldState& s, const std::string& path) {
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
    std::ostringstream out;
    out << kFormat << "\nrun_id " << s.runId << "\nscenario_digest " << s.scenarioDigest << "\nseed " << s.seed
        << "\nagents " << s.agents << "\nstart_ns " << s.startNs << "\nsaved_ns " << s.savedNs << "\ntick_ns " << s.tickNs << "\nmax_ticks "
        << s.maxTicks << "\n";
    for (const auto& [token, id] : s.idsByToken) {
        if (plainToken(token)) {
            out << "joined " << id << " " << token << "\n";
        }
    }
    const std::string partial = path + ".partial";
    {
        std::ofstream file(partial, std::ios::trunc);
        file << out.str();
        if (!file.flush()) {
            return core::Error{partial + ": write failed"};
        }
    }
    if (std::rename(partial.c_str(), path.c_str()) != 0) {
        return core::Error{path + ": cannot replace it"};
    }
    return true;
}

core::Result<std::optional<WorldState>> loadWorldState(const std::string& path) {
    if (!std::filesystem::exists(path)) {
        return std::optional<WorldState>();
    }
    const auto text = core::readInputFile(path, "the world's state");
    if (!text) {
        return core::Error{text.error()};
    }
    std::istringstream lines(text.value());
    std::string line;
    if (!std::getline(lines, line) || line != kFormat) {
        return core::Error{path + ": not a world state (its first line is not \"" + kFormat + "\")"};
    }
    WorldState s;
    for (int number = 2; std::getline(lines, line); ++number) {
        std::istringstream row(line);
        std::string key;
        row >> key;
        bool known = true;
        if (key == "run_id") {
            row >> s.runId;
        } else if (key == "scenario_digest") {
            row >> s.scenarioDigest;
        } else if (key == "seed") {
            row >> s.seed;
        } else if (key == "agents") {
            row >> s.agents;
        } else if (key == "start_ns") {
            row >> s.startNs;
        } else if (key == "saved_ns") {
            row >> s.savedNs;
        } else if (key == "tick_ns") {
            row >> s.tickNs;
        } else if (key == "max_ticks") {
            row >> s.maxTicks;
        } else if (key == "joined") {
            std::uint32_t id = 0;
            std::string token;
            row >> id >> token;
            s.idsByToken[token] = id;
        } else {
            known = false;
        }
        if (!known || !row || s.agents < 0 || s.tickNs < 0 || s.maxTicks < 0) {
            return core::Error{path + ":" + std::to_string(number) + ": not a world state line: " + line};
        }
    }
    if (s.runId.empty()) {
        return core::Error{path + ": names no run_id"};
    }
    return std::optional<WorldState>(std::move(s));
}

}  // namespace swarm::world
