// The world's parts without DDS: its timeline against the simulator's, when a waiting run starts or
// gives up, and how often refusals go out.
#include "swarm/world/world_parts.hpp"

#include <gtest/gtest.h>

#include "swarm/sim/simulation.hpp"
#include "test_support.hpp"

namespace swarm::world {
namespace {

constexpr long long kSecond = 1'000'000'000;

TEST(WorldTimeline, TheAreaChangesAtTheSimulatorsTicksIntoTheSimulatorsArea) {
    auto spec = config::loadScenario(test::sourcePath("scenarios/paper/p05.textproto"));  // grows 3 times
    ASSERT_TRUE(spec) << spec.error();
    const record::RunRecord simulated = sim::runScenario(spec.value(), {.recordSeries = true});
    ASSERT_EQ(simulated.areas.size(), 4u);

    WorldTimeline timeline(spec.value());
    timeline.start();
    std::vector<int> changedAt;
    // In two pieces, as the world's loop applies what the clock has reached.
    for (const long long until : {120LL, static_cast<long long>(spec.value().maxTicks)}) {
        for (const WorldTimeline::Step& step : timeline.advanceTo(until)) {
            if (!step.changedCells.empty()) {
                changedAt.push_back(step.tick);
            }
        }
    }
    EXPECT_EQ(changedAt,
              (std::vector<int>{simulated.areas[1].tick, simulated.areas[2].tick, simulated.areas[3].tick}));
    EXPECT_EQ(timeline.mapVersion(), 3u);
    EXPECT_EQ(timeline.area().insideCount(), simulated.areas.back().grid.insideCount());
    EXPECT_TRUE(timeline.advanceTo(10).empty()) << "ticks applied once";
}

TEST(WorldTimeline, FailuresFireAtTheirTicksAndAResumedWorldReplaysThemToTheSameRobots) {
    auto spec = config::loadScenario(test::sourcePath("scenarios/failures.textproto"));
    ASSERT_TRUE(spec) << spec.error();
    WorldTimeline live(spec.value());
    live.start();
    int failureTicks = 0;
    for (long long t = 1; t <= 130; ++t) {
        for (const WorldTimeline::Step& step : live.advanceTo(t)) {
            failureTicks += step.failuresApplied ? 1 : 0;
        }
    }
    EXPECT_EQ(failureTicks, 2) << "ticks 100 and 120";
    EXPECT_EQ(live.failedIds().size(), 4u);

    WorldTimeline resumed(spec.value());
    resumed.start();
    resumed.advanceTo(130);  // at once, as a world started again mid-run
    EXPECT_EQ(resumed.failedIds(), live.failedIds()) << "the same random draws, in the same order";
    EXPECT_EQ(resumed.appliedTick(), 130);
}

TEST(AssemblyRule, ARunStartsWhenAllHaveJoinedAndHearTheirStartNeighboursAndGivesUpAtTheTimeoutWithout) {
    const AssemblyRule rule{12, 20.0, std::nullopt};
    EXPECT_EQ(rule.decide(11, 11, 19 * kSecond, 0, 0), Assembly::Wait);
    EXPECT_EQ(rule.decide(12, 12, 19 * kSecond, 0, 0), Assembly::Start);
    EXPECT_EQ(rule.decide(12, 11, 19 * kSecond, 0, 0), Assembly::Wait) << "one robot would decide deaf";
    EXPECT_EQ(rule.decide(11, 11, 21 * kSecond, 0, 0), Assembly::GiveUp);
    EXPECT_EQ(rule.decide(12, 11, 21 * kSecond, 0, 0), Assembly::GiveUp);
    EXPECT_EQ(rule.decide(12, 12, 21 * kSecond, 0, 0), Assembly::Start) << "all here: late is not missing";
}

TEST(AssemblyRule, ASettlingRunStartsOnceNobodyHasJoinedForTheSettleTime) {
    const AssemblyRule rule{0, 20.0, 3.0};
    EXPECT_EQ(rule.decide(0, 0, 100 * kSecond, 0, 0), Assembly::Wait) << "nobody yet, and no timeout";
    EXPECT_EQ(rule.decide(5, 0, 12 * kSecond, 0, 10 * kSecond), Assembly::Wait);
    EXPECT_EQ(rule.decide(5, 0, 14 * kSecond, 0, 10 * kSecond), Assembly::Start)
        << "its robots' starts are not known before it starts";
}

TEST(RefusalPublisher, RefusalsGoOutWhenTheyChangeAtMostOnceASecond) {
    RefusalPublisher publisher;
    RefusalPublisher::Counts counts{};
    EXPECT_FALSE(publisher.due(counts, 5 * kSecond)) << "none refused";
    counts[1] = 1;
    EXPECT_TRUE(publisher.due(counts, 5 * kSecond));
    counts[1] = 2;
    EXPECT_FALSE(publisher.due(counts, 5 * kSecond + kSecond / 2));
    EXPECT_TRUE(publisher.due(counts, 6 * kSecond + 1));
    EXPECT_FALSE(publisher.due(counts, 9 * kSecond)) << "unchanged";
}

}  // namespace
}  // namespace swarm::world
