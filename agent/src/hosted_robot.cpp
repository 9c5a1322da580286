#include "swarm/agent/hosted_robot.hpp"

#include <algorithm>

#include "swarm/agent/reports.hpp"
#include "swarm/agent/start_position.hpp"
#include "swarm/core/controllers.hpp"
#include "swarm/core/link_model.hpp"

namespace swarm::agent {

using core::Vec2;

void HostedRobot::take(const config::ScenarioSpec& spec, const std::optional<BodyState>& body,
                       std::optional<BodyFile> bodyFile, dds::Roster& roster, long long nowNs) {
    const std::uint32_t self = id();
    if (bodyFile) {
        bodyFile_.emplace(std::move(*bodyFile));
    }
    robot_.emplace(self, body ? Vec2(body->x, body->y) : startPosition(spec, self), spec.robot,
                   core::makeController(spec.controller, spec.robot), spec.noise.actuatorDelayTicks,
                   body ? Vec2(body->vx, body->vy) : Vec2::Zero());
    distanceBefore_ = body ? body->distance : 0.0;
    seq_ = body ? body->seq : 0;
    rng_.emplace(spec.seed, self);
    perception_.emplace(self, spec.robot, spec.noise, spec.link, spec.partitions, spec.tickMs);
    intake_.emplace(
        self,
        dds::BeaconCheck::forRun(spec.map.width(), spec.map.height(), spec.robot.speedCellsPerTick,
                                 static_cast<std::uint32_t>(spec.agents)),
        *perception_, roster, refusals_, counters_);
    hearing_.emplace(self, robot_->position(), startPositions(spec), spec.robot.perceptionCells);
    listeningSinceNs_ = nowNs;
}

bool HostedRobot::hearBeforeStart(std::span<const KeptBeacon> taken) {
    for (const KeptBeacon& k : taken) {
        if (intake_->screen(k.message, k.from, 0) == Heard::Believed) {
            hearing_->heard(k.message, k.from);
        }
    }
    if (reportedHeard_ == static_cast<std::int64_t>(hearing_->neighboursHeard())) {
        return false;
    }
    reportedHeard_ = hearing_->neighboursHeard();
    return true;
}

void HostedRobot::takeKept(long long tick) {
    for (const KeptBeacon& k : hearing_->takeKept()) {
        intake_->take(k.message, k.from, tick, robot_->position(), *rng_);
    }
}

void HostedRobot::hear(std::span<const KeptBeacon> taken, long long tick, long long nowNs) {
    for (const KeptBeacon& k : taken) {
        intake_->take(k.message, k.from, tick, robot_->position(), *rng_);
    }
    perception_->perceive(robot_->position(), static_cast<int>(tick), *rng_, perceived_, &delivered_);
    for (const core::Beacon& b : delivered_) {
        counters_.delivered(b, tick, nowNs);
    }
}

core::Status HostedRobot::decideAndMove(long long tick, const RobotWorld& world,
                                        std::span<const core::Cell> areaChanges,
                                        const core::PheromoneField* field) {
    // Any map change updates the process's copy; only one within d_max releases a converged robot.
    const bool released =
        core::changedWithin(areaChanges, robot_->position(), world.spec.robot.perceptionCells) ||
        core::anyHeals(world.spec.partitions, static_cast<int>(tick));
    robot_->move(robot_->decide(perceived_, world.spec.map, world.boundary, released, *rng_, field),
                 world.spec.map);
    if (const auto fault = core::positionFault(id(), robot_->position(), world.spec.map)) {
        return core::Error{"agent " + std::to_string(id()) + ": tick " + std::to_string(tick) + ": " +
                           *fault + "; it stops"};
    }
    return {};
}

msg::Beacon HostedRobot::beacon(long long tick, long long nowNs) {
    return beaconOf(id(), *robot_, tick, ++seq_, nowNs);
}

core::Status HostedRobot::keep(long long tick, const std::string& runId, int participantId) {
    if (bodyFile_) {
        const BodyState now{runId,
                            tick,
                            robot_->position().x(),
                            robot_->position().y(),
                            robot_->lastMove().x(),
                            robot_->lastMove().y(),
                            seq_,
                            distance(),
                            participantId};
        return bodyFile_->write(now);
    }
    return {};
}

std::optional<msg::Telemetry> HostedRobot::telemetry(long long tick, const dds::Refusals* processRefusals) {
    if (tick - lastTelemetryTick_ < kTelemetryEveryTicks) {
        return std::nullopt;
    }
    lastTelemetryTick_ = tick;
    RobotReport report{id(), tick, distance(), perception_->heldCount(), {}};
    perception_->visitFreshInRange(robot_->position(), static_cast<int>(tick),
                                   [&report](const core::Beacon& b) { ++report.freshInRangeByNode[b.node]; });
    return telemetryOf(report, counters_,
                       processRefusals ? refusals_.plus(*processRefusals) : refusals_.byFault());
}

void HostedRobot::release() {
    if (bodyFile_) {
        bodyFile_->remove();
    }
}

}  // namespace swarm::agent
