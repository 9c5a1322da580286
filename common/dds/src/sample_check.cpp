#include "swarm/dds/sample_check.hpp"

#include <algorithm>
#include <cmath>

namespace swarm::dds {

namespace {
constexpr double kMapMarginCells = 1.0;  // a robot stands inside the map; a cell of slack for rounding
}  // namespace

const char* faultName(SampleFault fault) {
    switch (fault) {
        case SampleFault::NotFinite:
            return "not_finite";
        case SampleFault::OffMap:
            return "off_map";
        case SampleFault::ImplausibleMove:
            return "implausible_move";
        case SampleFault::UnknownId:
            return "unknown_id";
        case SampleFault::Impersonation:
            return "impersonation";
        case SampleFault::ForeignState:
            return "foreign_state";
        case SampleFault::BadTile:
            return "bad_tile";
        case SampleFault::BadTick:
            return "bad_tick";
    }
    return "unknown";
}

std::string hexOf(const SenderKey& key) {
    static constexpr char kDigits[] = "0123456789abcdef";
    std::string hex;
    for (const std::uint8_t byte : key) {
        hex += kDigits[byte >> 4];
        hex += kDigits[byte & 0xf];
    }
    return hex;
}

std::optional<SenderKey> senderKeyFromHex(const std::string& hex) {
    SenderKey key{};
    if (hex.size() != 2 * key.size()) {
        return std::nullopt;
    }
    const auto digit = [](char c) -> int {
        if (c >= '0' && c <= '9') {
            return c - '0';
        }
        if (c >= 'a' && c <= 'f') {
            return c - 'a' + 10;
        }
        return -1;
    };
    for (std::size_t i = 0; i < key.size(); ++i) {
        const int high = digit(hex[2 * i]);
        const int low = digit(hex[2 * i + 1]);
        if (high < 0 || low < 0) {
            return std::nullopt;
        }
        key[i] = static_cast<std::uint8_t>(high * 16 + low);
    }
    return key;
}

BeaconCheck BeaconCheck::forRun(double mapWidthCells, double mapHeightCells, double speedCellsPerTick,
                                std::uint32_t agents) {
    return BeaconCheck(mapWidthCells, mapHeightCells, 1.5 * speedCellsPerTick, agents);
}

BeaconCheck::BeaconCheck(double mapWidthCells, double mapHeightCells, double maxMoveCells,
                         std::uint32_t agents)
    : width_(mapWidthCells), height_(mapHeightCells), maxMove_(maxMoveCells), agents_(agents) {}

std::optional<SampleFault> BeaconCheck::check(const BeaconClaim& claim, const SenderKey& sender,
                                              Roster& roster, long long nowTick) const {
    if (!std::isfinite(claim.x) || !std::isfinite(claim.y) || !std::isfinite(claim.vx) ||
        !std::isfinite(claim.vy)) {
        return SampleFault::NotFinite;
    }
    if (claim.x < -kMapMarginCells || claim.y < -kMapMarginCells || claim.x > width_ + kMapMarginCells ||
        claim.y > height_ + kMapMarginCells) {
        return SampleFault::OffMap;
    }
    if (std::hypot(claim.vx, claim.vy) > maxMove_) {
        return SampleFault::ImplausibleMove;
    }
    if (claim.tick > nowTick + 1) {
        return SampleFault::BadTick;
    }
    return roster.admit(claim.agentId, sender, agents_);
}

void Roster::assign(std::uint32_t agentId, const SenderKey& participant) {
    assigned_[agentId] = participant;
    firstSpeakers_.erase(agentId);
}

std::optional<SenderKey> Roster::holderOf(std::uint32_t agentId) const {
    const auto assigned = assigned_.find(agentId);
    return assigned != assigned_.end() ? std::optional(assigned->second) : std::nullopt;
}

std::optional<SampleFault> Roster::admit(std::uint32_t agentId, const SenderKey& sender,
                                         std::uint32_t agents) {
    if (const auto assigned = assigned_.find(agentId); assigned != assigned_.end()) {
        return assigned->second == sender ? std::nullopt : std::optional(SampleFault::Impersonation);
    }
    if (agentId >= agents) {
        return SampleFault::UnknownId;
    }
    const auto first = firstSpeakers_.try_emplace(agentId, sender).first;
    return first->second == sender ? std::nullopt : std::optional(SampleFault::Impersonation);
}

std::size_t Roster::speakers() const {
    std::set<SenderKey> speaking;
    for (const auto& held : {assigned_, firstSpeakers_}) {
        for (const auto& [id, participant] : held) {
            speaking.insert(participant);
        }
    }
    return speaking.size();
}

bool Refusals::count(SampleFault fault, const SenderKey& sender) {
    ++counts_[static_cast<int>(fault)];
    return reported_.emplace(sender, static_cast<int>(fault)).second;
}

std::array<std::uint64_t, kSampleFaultKinds> Refusals::plus(const Refusals& other) const {
    std::array<std::uint64_t, kSampleFaultKinds> sum = counts_;
    for (std::size_t i = 0; i < sum.size(); ++i) {
        sum[i] += other.counts_[i];
    }
    return sum;
}

void Presence::arrived(const SenderKey& participant) {
    std::lock_guard<std::mutex> lock(mutex_);
    here_.insert(participant);
    left_.erase(participant);
}

void Presence::left(const SenderKey& participant) {
    std::lock_guard<std::mutex> lock(mutex_);
    here_.erase(participant);
    left_.insert(participant);
}

bool Presence::isHere(const SenderKey& participant) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return here_.count(participant) > 0;
}

bool Presence::hasLeft(const SenderKey& participant) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return left_.count(participant) > 0;
}

std::size_t Presence::count() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return here_.size();
}

SenderKey worldPrefix(const std::string& runId, int incarnation) {
    SenderKey prefix{};
    prefix[0] = 0x01;  // eProsima's vendor id, as Fast DDS starts every prefix
    prefix[1] = 0x0f;
    std::uint64_t hash = 14695981039346656037ULL;  // FNV-1a
    const auto mix = [&hash](unsigned char byte) {
        hash ^= byte;
        hash *= 1099511628211ULL;
    };
    for (const char c : runId) {
        mix(static_cast<unsigned char>(c));
    }
    for (std::size_t i = 2; i < prefix.size(); ++i) {
        mix(static_cast<unsigned char>(incarnation));
        mix(static_cast<unsigned char>(i));
        prefix[i] = static_cast<std::uint8_t>(hash >> 56);
    }
    return prefix;
}

WorldSource::WorldSource(const std::string& runId) {
    for (int k = 0; k < kWorldIncarnations; ++k) {
        worlds_.push_back(worldPrefix(runId, k));
    }
}

bool WorldSource::believe(const SenderKey& sender, const Presence& presence) {
    if (!worlds_.empty()) {
        if (std::find(worlds_.begin(), worlds_.end(), sender) == worlds_.end()) {
            return false;
        }
        if (world_ && *world_ != sender) {
            ++successions_;  // a later incarnation: the world restarted
        }
        world_ = sender;
        return true;
    }
    if (world_ && *world_ != sender && presence.hasLeft(*world_) && !presence.hasLeft(sender)) {
        world_ = sender;
        ++successions_;
    }
    if (!world_) {
        world_ = sender;
    }
    return *world_ == sender;
}

}  // namespace swarm::dds
