#include "swarm/dds/beacon_check.hpp"

#include <cmath>
#include <numeric>

namespace swarm::dds {

namespace {
constexpr double kMapMarginCells = 1.0;  // a robot stands inside the map; a cell of slack for rounding
}  // namespace

const char* faultName(BeaconFault fault) {
    switch (fault) {
        case BeaconFault::NotFinite:
            return "not_finite";
        case BeaconFault::OffMap:
            return "off_map";
        case BeaconFault::ImplausibleMove:
            return "implausible_move";
        case BeaconFault::UnknownId:
            return "unknown_id";
        case BeaconFault::Impersonation:
            return "impersonation";
    }
    return "unknown";
}

std::string hexOf(const std::array<std::uint8_t, 12>& key) {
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

BeaconCheck::BeaconCheck(double mapWidthCells, double mapHeightCells, double maxMoveCells, std::uint32_t agents)
    : width_(mapWidthCells), height_(mapHeightCells), maxMove_(maxMoveCells), agents_(agents) {}

BeaconVerdict BeaconCheck::check(const BeaconClaim& claim, const SenderKey& sender, const Roster& roster) {
    if (!std::isfinite(claim.x) || !std::isfinite(claim.y) || !std::isfinite(claim.vx) ||
        !std::isfinite(claim.vy)) {
        return refuse(BeaconFault::NotFinite, sender);
    }
    if (claim.x < -kMapMarginCells || claim.y < -kMapMarginCells || claim.x > width_ + kMapMarginCells ||
        claim.y > height_ + kMapMarginCells) {
        return refuse(BeaconFault::OffMap, sender);
    }
    if (std::hypot(claim.vx, claim.vy) > maxMove_) {
        return refuse(BeaconFault::ImplausibleMove, sender);
    }
    const auto assigned = roster.find(claim.agentId);
    if (assigned == roster.end()) {
        return claim.agentId < agents_ ? BeaconVerdict{} : refuse(BeaconFault::UnknownId, sender);
    }
    if (assigned->second != sender) {
        return refuse(BeaconFault::Impersonation, sender);
    }
    return {};
}

std::uint64_t BeaconCheck::rejectedTotal() const {
    return std::accumulate(rejected_.begin(), rejected_.end(), std::uint64_t{0});
}

BeaconVerdict BeaconCheck::refuse(BeaconFault fault, const SenderKey& sender) {
    ++rejected_[static_cast<int>(fault)];
    const bool first = reported_.emplace(sender, static_cast<int>(fault)).second;
    return {fault, first};
}

}  // namespace swarm::dds
