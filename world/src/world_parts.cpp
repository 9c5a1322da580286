#include "swarm/world/world_parts.hpp"

#include "swarm/schedule/schedule.hpp"

namespace swarm::world {

WorldTimeline::WorldTimeline(const config::ScenarioSpec& spec)
    : spec_(spec), area_(spec.map), rng_(spec.seed, schedule::kWorldStream) {}

void WorldTimeline::start() {
    schedule::initialPositions(spec_, rng_);  // drawn and dropped: each agent places itself
    alive_.assign(static_cast<std::size_t>(spec_.agents), true);
}

std::vector<WorldTimeline::Step> WorldTimeline::advanceTo(long long tick) {
    std::vector<Step> steps;
    for (long long t = appliedTick_ + 1; t <= tick; ++t) {
        appliedTick_ = t;
        schedule::ScheduledChanges changes =
            schedule::applyScheduledChanges(spec_, static_cast<int>(t), area_, alive_, rng_);
        if (!changes.changedCells.empty()) {
            ++mapVersion_;
        }
        steps.push_back({static_cast<int>(t), std::move(changes.changedCells), changes.failuresApplied});
    }
    return steps;
}

std::vector<std::uint32_t> WorldTimeline::failedIds() const {
    std::vector<std::uint32_t> failed;
    for (std::uint32_t i = 0; i < alive_.size(); ++i) {
        if (!alive_[i]) {
            failed.push_back(i);
        }
    }
    return failed;
}

Assembly AssemblyRule::decide(int joined, int hearingAll, long long nowNs, long long bootNs,
                              long long lastJoinNs) const {
    if (settleSeconds) {
        return joined > 0 && nowNs - lastJoinNs > static_cast<long long>(*settleSeconds * 1e9)
                   ? Assembly::Start
                   : Assembly::Wait;
    }
    if (joined >= expected && hearingAll >= expected) {
        return Assembly::Start;
    }
    return nowNs - bootNs > static_cast<long long>(joinTimeoutSeconds * 1e9) ? Assembly::GiveUp
                                                                             : Assembly::Wait;
}

bool RefusalPublisher::due(const Counts& counts, long long nowNs) {
    if (counts == published_ || nowNs - publishedNs_ < 1'000'000'000LL) {
        return false;
    }
    published_ = counts;
    publishedNs_ = nowNs;
    return true;
}

}  // namespace swarm::world
