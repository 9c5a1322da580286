#include "swarm/core/perception.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "swarm/config/scenario.hpp"
#include "swarm/sim/simulation.hpp"
#include "test_support.hpp"

using namespace swarm;
using core::Beacon;
using core::Offered;
using core::Perceived;
using core::Perception;
using core::Vec2;

namespace {

constexpr double kTickMs = 100.0;

core::NoiseParams staleAfter(int ticks) {
    core::NoiseParams noise;
    noise.staleTicks = ticks;
    return noise;
}

core::LinkParams latency(double ms) {
    core::LinkParams link;
    link.latencyMs = ms;
    return link;
}

std::vector<std::uint32_t> idsPerceived(Perception& p, const Vec2& at, int now, core::Rng& rng) {
    std::vector<Perceived> out;
    p.perceive(at, now, rng, out);
    std::vector<std::uint32_t> ids;
    for (const Perceived& n : out) {
        ids.push_back(n.id);
    }
    return ids;
}

}  // namespace

TEST(Perception, ABeaconIsUsedFromTheFirstTickAfterItsLatencyFromTheNextTicksStartRanOut) {
    core::Rng rng(1, 0);
    Perception p(0, core::RobotParams{}, staleAfter(10), latency(150), {}, kTickMs);
    // Sent in tick 3: due at the start of tick 4 plus 150 ms, i.e. at 550 ms; tick 5 starts at 500, tick 6 at
    // 600.
    EXPECT_EQ(p.offer({1, {12, 10}, 3}, {10, 10}, 4, rng), Offered::InFlight);
    EXPECT_TRUE(idsPerceived(p, {10, 10}, 4, rng).empty());
    EXPECT_TRUE(idsPerceived(p, {10, 10}, 5, rng).empty());
    EXPECT_EQ(idsPerceived(p, {10, 10}, 6, rng), std::vector<std::uint32_t>{1});
}

TEST(Perception, TheNewestSentTickWinsWhateverOrderTheBeaconsCameIn) {
    core::Rng rng(1, 0);
    Perception p(0, core::RobotParams{}, staleAfter(10), core::LinkParams{}, {}, kTickMs);
    p.offer({1, {13, 10}, 5}, {10, 10}, 6, rng);
    p.offer({1, {12, 10}, 4}, {10, 10}, 6, rng);  // overtaken by the newer one
    std::vector<Perceived> out;
    std::vector<Beacon> delivered;
    p.perceive({10, 10}, 6, rng, out, &delivered);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].pos, Vec2(13, 10));
    EXPECT_EQ(delivered.size(), 2u);  // both arrived; the counters see both
}

TEST(Perception, StaleTicksCountFromTheFreshestBeaconPossibleSoZeroMeansOnlyTheTickBefore) {
    core::Rng rng(1, 0);
    Perception zero(0, core::RobotParams{}, staleAfter(0), core::LinkParams{}, {}, kTickMs);
    zero.offer({1, {12, 10}, 4}, {10, 10}, 5, rng);
    EXPECT_EQ(idsPerceived(zero, {10, 10}, 5, rng), std::vector<std::uint32_t>{1});
    EXPECT_TRUE(idsPerceived(zero, {10, 10}, 6, rng).empty());

    Perception two(0, core::RobotParams{}, staleAfter(2), core::LinkParams{}, {}, kTickMs);
    two.offer({1, {12, 10}, 4}, {10, 10}, 5, rng);
    EXPECT_EQ(idsPerceived(two, {10, 10}, 7, rng), std::vector<std::uint32_t>{1});
    EXPECT_TRUE(idsPerceived(two, {10, 10}, 8, rng).empty());
}

TEST(Perception, BeaconsFromBeyondRangeOrAcrossAPartitionAreNotOnTheLinkAndLostOnesAreSaid) {
    core::Rng rng(1, 0);
    core::Partition cut{0, 50, {3}};
    core::LinkParams allLost;
    allLost.lossProbability = 1.0;
    Perception p(0, core::RobotParams{20.0, 0.2}, staleAfter(10), allLost, {cut}, kTickMs);
    EXPECT_EQ(p.offer({1, {31, 10}, 1}, {10, 10}, 2, rng), Offered::NotForUs);  // 21 cells away
    EXPECT_EQ(p.offer({3, {11, 10}, 1}, {10, 10}, 2, rng), Offered::NotForUs);  // on the other side
    EXPECT_EQ(p.offer({2, {11, 10}, 1}, {10, 10}, 2, rng), Offered::Lost);
    EXPECT_TRUE(idsPerceived(p, {10, 10}, 2, rng).empty());
}

TEST(Perception, ANeighbourForgottenWhileSurelyStillInReachIsSaidSilencedOneThatMayHaveLeftIsNot) {
    core::Rng rng(1, 0);
    core::Partition cut{20, 50, {4}};
    // Range 10 cells, 0.2 cells a tick: forgotten at tick 13, 12 ticks after its beacon of tick 1, a robot
    // has moved at most 2.4 cells.
    Perception p(0, core::RobotParams{10.0, 0.2}, staleAfter(10), core::LinkParams{}, {cut}, kTickMs);
    p.offer({1, {17, 10}, 1}, {10, 10}, 2, rng);  // 7 cells: 9.4 at most now, still in reach
    p.offer({2, {18, 10}, 1}, {10, 10}, 2, rng);  // 8 cells: may be 10.4 away now
    EXPECT_EQ(idsPerceived(p, {10, 10}, 12, rng), (std::vector<std::uint32_t>{1, 2}));
    EXPECT_TRUE(p.silencedInReach().empty());
    EXPECT_TRUE(idsPerceived(p, {10, 10}, 13, rng).empty());
    EXPECT_EQ(p.silencedInReach(), std::vector<std::uint32_t>{1});
    EXPECT_TRUE(idsPerceived(p, {10, 10}, 14, rng).empty());
    EXPECT_TRUE(p.silencedInReach().empty()) << "said once, when forgotten";

    p.offer({4, {11, 10}, 18}, {10, 10}, 19, rng);
    p.offer({5, {11, 10}, 18}, {10, 10}, 19, rng);
    EXPECT_EQ(idsPerceived(p, {10, 10}, 19, rng), (std::vector<std::uint32_t>{4, 5}));
    idsPerceived(p, {10, 10}, 30, rng);
    EXPECT_EQ(p.silencedInReach(), std::vector<std::uint32_t>{5}) << "robot 4 is behind a partition";
}

TEST(Perception, SensedDirectlyTheSameRobotsAreInReachAsOnTheLink) {
    core::Rng rng(1, 0);
    const core::Partition cut{0, 50, {3}};
    const Perception p(0, core::RobotParams{20.0, 0.2}, staleAfter(10), core::LinkParams{}, {cut}, kTickMs);
    std::vector<core::Perceived> out;
    p.senseDirectly(1, {31, 10}, {10, 10}, 2, rng, out);  // 21 cells away
    p.senseDirectly(3, {11, 10}, {10, 10}, 2, rng, out);  // on the other side of the partition
    EXPECT_TRUE(out.empty());
    p.senseDirectly(2, {11, 10}, {10, 10}, 2, rng, out);
    p.senseDirectly(3, {11, 10}, {10, 10}, 50, rng, out);  // healed
    ASSERT_EQ(out.size(), 2u);
    EXPECT_EQ(out[0].id, 2u);
    EXPECT_EQ(out[1].id, 3u);
}

TEST(Perception, TheSimulatorAndAnAgentFedTheSameBeaconsHoldTheSameNeighboursTickByTick) {
    // A run with latency, a partition, failures and a short memory, and no draw that decides anything (no
    // loss, no jitter, no range noise), so that the order in which beacons come cannot matter: the simulator
    // offers them in its spatial index's order, an agent in the order DDS hands them over.
    auto loaded = config::loadScenario(test::sourcePath("scenarios/circle.textproto"));
    ASSERT_TRUE(loaded) << loaded.error();
    config::ScenarioSpec spec = loaded.value();
    spec.agents = 30;
    spec.maxTicks = 80;
    spec.stopAtConvergence = false;
    spec.link = latency(250);
    spec.noise = staleAfter(3);
    spec.partitions = {core::Partition{10, 30, {0, 1, 2, 3}}};
    spec.failures = {config::Failure{20, 0, {5, 6, 9, 10}}};
    sim::Simulation sim(spec);

    std::vector<Perception> agents;
    std::vector<core::Rng> rngs;
    for (std::uint32_t id = 0; id < 30; ++id) {
        agents.emplace_back(id, spec.robot, spec.noise, spec.link, spec.partitions, spec.tickMs);
        rngs.emplace_back(99, id);
    }
    std::size_t compared = 0;
    std::size_t failedHeld = 0;  // a failed robot's last beacons still held: the case the agents differed on
    while (!sim.finished()) {
        const int now = sim.tick() + 1;
        const record::Frame before = sim.frame();  // everyone's beacon of tick now - 1
        ASSERT_TRUE(sim.step() || sim.finished());
        for (std::uint32_t self = 0; self < 30; ++self) {
            if (!sim.alive(self)) {
                continue;
            }
            const Vec2 at = before.robots[self].pos;
            // The agent takes every beacon its cells carry, farthest robots included, highest id first.
            for (auto it = before.robots.rbegin(); it != before.robots.rend(); ++it) {
                if (it->id != self && it->alive) {
                    agents[self].offer({it->id, it->pos, now - 1}, at, now, rngs[self]);
                }
            }
            std::vector<Perceived> out;
            agents[self].perceive(at, now, rngs[self], out);
            const auto& simHeld = sim.perception(self).held();
            const auto& agentHeld = agents[self].held();
            ASSERT_EQ(simHeld.size(), agentHeld.size()) << "robot " << self << " at tick " << now;
            for (auto s = simHeld.begin(), a = agentHeld.begin(); s != simHeld.end(); ++s, ++a) {
                EXPECT_EQ(s->first, a->first);
                EXPECT_EQ(s->second.sentTick, a->second.sentTick) << "robot " << self << " tick " << now;
                EXPECT_EQ(s->second.pos, a->second.pos);
            }
            ++compared;
            failedHeld +=
                now >= 20 ? agentHeld.count(5) + agentHeld.count(6) + agentHeld.count(9) + agentHeld.count(10)
                          : 0;
        }
    }
    EXPECT_GT(compared, 2000u);
    EXPECT_GT(failedHeld, 0u);
}
