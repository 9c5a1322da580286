#include "swarm/dds/sample_check.hpp"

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

BeaconCheck BeaconCheck::forRun(double mapWidthCells, double mapHeightCells, double speedCellsPerTick,
                                std::uint32_t agents) {
    return BeaconCheck(mapWidthCells, mapHeightCells, 1.5 * speedCellsPerTick, agents);
}

BeaconCheck::BeaconCheck(double mapWidthCells, double mapHeightCells, double maxMoveCells,
                         std::uint32_t agents)
    : width_(mapWidthCells), height_(mapHeightCells), maxMove_(maxMoveCells), agents_(agents) {}

std::optional<SampleFault> BeaconCheck::check(const BeaconClaim& claim, const SenderKey& sender,
                                              const Roster& roster) const {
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
    return speakerFault(claim.agentId, sender, roster, agents_);
}

std::optional<SampleFault> speakerFault(std::uint32_t agentId, const SenderKey& sender, const Roster& roster,
                                        std::uint32_t agents) {
    const auto assigned = roster.find(agentId);
    if (assigned == roster.end()) {
        return agentId < agents ? std::nullopt : std::optional(SampleFault::UnknownId);
    }
    if (assigned->second != sender) {
        return SampleFault::Impersonation;
    }
    return std::nullopt;
}

bool Refusals::count(SampleFault fault, const SenderKey& sender) {
    ++counts_[static_cast<int>(fault)];
    return reported_.emplace(sender, static_cast<int>(fault)).second;
}

void Departures::add(const SenderKey& participant) {
    std::lock_guard<std::mutex> lock(mutex_);
    left_.insert(participant);
}

bool Departures::contains(const SenderKey& participant) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return left_.count(participant) > 0;
}

bool WorldSource::believe(const SenderKey& sender, const Departures& departed) {
    if (world_ && *world_ != sender && departed.contains(*world_) && !departed.contains(sender)) {
        world_ = sender;
        ++successions_;
    }
    if (!world_) {
        world_ = sender;
    }
    return *world_ == sender;
}

}  // namespace swarm::dds
