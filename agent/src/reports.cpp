#include "swarm/agent/reports.hpp"

namespace swarm::agent {

msg::Beacon beaconOf(std::uint32_t self, const core::Robot& robot, long long tick, std::uint64_t seq,
                     long long stampNs) {
    msg::Beacon beacon;
    beacon.agent_id(self);
    beacon.seq(seq);
    beacon.stamp_ns(stampNs);
    beacon.tick(static_cast<std::uint32_t>(tick));
    beacon.x(robot.position().x());
    beacon.y(robot.position().y());
    beacon.vx(robot.lastMove().x());
    beacon.vy(robot.lastMove().y());
    beacon.state(robot.controller().broadcast());
    beacon.converged(robot.converged());
    return beacon;
}

msg::Telemetry telemetryOf(const RobotReport& robot, const BeaconCounters& counters,
                           const std::array<std::uint64_t, dds::kSampleFaultKinds>& refused) {
    msg::Telemetry t;
    t.agent_id(robot.self);
    t.tick(static_cast<std::uint32_t>(robot.tick));
    t.distance(robot.distance);
    t.neighbours_heard(static_cast<std::uint32_t>(robot.neighboursHeld));
    std::uint32_t fresh = 0;
    for (const auto& [node, count] : robot.freshInRangeByNode) {
        fresh += count;
    }
    t.in_range_fresh(fresh);
    t.beacons_received(counters.received);
    t.beacons_lost(counters.lost);
    t.loop_overruns(counters.overruns);
    t.beacon_age_sum_ms(counters.ageSumMs);
    t.beacon_ages(counters.received);
    t.samples_rejected(refused);
    std::map<std::uint32_t, msg::NodeDelivery> byNode;
    for (const auto& [node, count] : robot.freshInRangeByNode) {
        byNode[node].in_range_fresh(count);
    }
    for (const auto& [node, from] : counters.byNode) {
        byNode[node].beacon_age_sum_ms(from.ageSumMs);
        byNode[node].beacon_ages(from.received);
        byNode[node].beacons_lost(from.lost);
    }
    for (auto& [node, delivery] : byNode) {
        delivery.node(node);
        t.by_node().push_back(delivery);
    }
    return t;
}

}  // namespace swarm::agent
